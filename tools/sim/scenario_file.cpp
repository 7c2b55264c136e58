#include "tools/sim/scenario_file.h"

#include <stdexcept>

#include "core/config_file.h"
#include "core/config_reader.h"

namespace skidvio::sim {

ScenarioFile loadScenarioFile(const std::string& path, const std::string& scenario, bool scenario_given,
                              bool allow_seed) {
  YAML::Node doc = loadYamlFile(path, "scenario");
  ConfigReader root(doc, path);
  ScenarioFile out;
  std::string file_seed;
  if (root.read("seed", file_seed)) {
    if (!allow_seed) throw root.error("seed", "not taken here: the seeds come from the command line");
    try {
      std::size_t used = 0;
      // stoull takes "-1" as 2^64 - 1: only digits are a seed.
      if (file_seed.empty() || file_seed.find_first_not_of("0123456789") != std::string::npos)
        throw std::invalid_argument("not digits");
      out.seed = std::stoull(file_seed, &used);
      if (used != file_seed.size()) throw std::invalid_argument("trailing text");
    } catch (const std::exception&) {
      throw root.error("seed", "expected a non-negative integer");
    }
  }
  if (scenario_given && root.has("scenario")) {
    std::string named;
    root.read("scenario", named);
    if (named != scenario) throw root.error("scenario", "'" + named + "' differs from --scenario " + scenario);
  }
  out.options = readSimulatorOptions(root, scenario);
  root.finish();
  return out;
}

}  // namespace skidvio::sim
