#pragma once
/// A scenario file, as `skidvio simulate --scenario-file` and `skidvio
/// montecarlo --scenario-file` read it (docs/simulator.md): `scenario: NAME`
/// (optional) selects the built-in base, `seed` (optional) a seed, every
/// other key overrides the base's options. A dataset's simulator.yaml is one.
#include <cstdint>
#include <optional>
#include <string>

#include "tools/sim/simulator_options.h"

namespace skidvio::sim {

struct ScenarioFile {
  SimulatorOptions options;
  std::optional<std::uint64_t> seed;  ///< the file's `seed`, digits only
};

/// Reads `path` over the built-in `scenario`. With `scenario_given` (the
/// caller's --scenario was set by the user) a different `scenario:` in the
/// file is an error; without `allow_seed` any `seed:` is. Throws InputError
/// naming the file and line (unknown keys, values out of range, unreadable file).
ScenarioFile loadScenarioFile(const std::string& path, const std::string& scenario, bool scenario_given,
                              bool allow_seed);

}  // namespace skidvio::sim
