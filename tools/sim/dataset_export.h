#pragma once
/// Writes a simulation as a dataset folder (DESIGN.md section 10) through
/// DatasetWriter: imu0, wheel0, cam0/tracks.csv, groundtruth, gps0,
/// truth/xi.csv, plus the effective configuration beside the data:
///   <dir>/config.yaml     the robot config (skidvio config format)
///   <dir>/simulator.yaml  the simulator options and the seed
/// so `skidvio simulate --config <dir>/config.yaml --scenario-file
/// <dir>/simulator.yaml` reproduces the same bytes.
#include <cstdint>
#include <filesystem>
#include <string>

#include "core/config_file.h"
#include "tools/sim/drawn_robot.h"
#include "tools/sim/simulator.h"

namespace skidvio::sim {

void writeSimulatedDataset(const SimulatedData& data, const std::filesystem::path& dir);

/// The YAML text of simulator.yaml: `seed` and every simulator option.
std::string simulatorOptionsYaml(const SimulatorOptions& options, std::uint64_t seed);

/// Writes config.yaml and simulator.yaml into dir.
void writeSimulationConfig(const SkidvioConfig& config, const SimulatorOptions& options, std::uint64_t seed,
                           const std::filesystem::path& dir);

/// Writes truth/robot.yaml (drawnRobotYaml) into dir: what was drawn for a
/// `--robots drawn` / `--robot-draw` dataset, beside truth/xi.csv.
void writeDrawnRobot(const RobotConfig& base, const DrawnRobot& drawn, const std::filesystem::path& dir);

}  // namespace skidvio::sim
