#pragma once
/// A simulated dataset folder as `skidvio simulate --scenario S --seed N`
/// writes it: the built-in robot (config/sim_robot.yaml), the data and the
/// config.yaml a run reads, for the tests that run the tools on a folder.
#include <cstdint>
#include <filesystem>
#include <string>

#include "core/config_file.h"
#include "tools/sim/dataset_export.h"
#include "tools/sim/simulator.h"

namespace skidvio::test {

/// Simulates `robot` on `options` with `seed` into `dataset` (the data and
/// the config.yaml of that robot); returns the data (its truth).
inline sim::SimulatedData writeDataset(const SkidvioConfig& robot, const sim::SimulatorOptions& options,
                                       std::uint64_t seed, const std::filesystem::path& dataset) {
  sim::SimulatedData data = sim::simulate(robot.robot, options, seed);
  sim::writeSimulatedDataset(data, dataset);
  sim::writeSimulationConfig(robot, options, seed, dataset);
  return data;
}

/// Simulates `scenario` with `seed` into `dataset`; returns the data (its
/// truth) for the test to compare with.
inline sim::SimulatedData writeBuiltinDataset(const std::filesystem::path& dataset, const std::string& scenario,
                                              std::uint64_t seed) {
  const SkidvioConfig robot = loadConfigFile(std::string(SKIDVIO_SOURCE_DIR) + "/config/sim_robot.yaml");
  return writeDataset(robot, sim::builtinScenario(scenario), seed, dataset);
}

}  // namespace skidvio::test
