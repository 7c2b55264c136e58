#pragma once
/// The `filter:` section of a config file (docs/config.md) and the mapping
/// of the robot's sensor and kinematics options onto the estimator.
#include "core/config_reader.h"
#include "core/robot_config.h"
#include "filter/estimator.h"

namespace skidvio {

/// Config names of KinematicsMode: xi | ordinary | ordinary-b.
const EnumNames<KinematicsMode>& kinematicsModeNames();

/// Reads the filter's own knobs (`in` is the `filter:` section).
void readEstimatorOptions(ConfigReader& in, EstimatorOptions& options);
void writeEstimatorOptions(ConfigWriter& out, const EstimatorOptions& options);

/// Copies what the robot config says (IMU and wheel noise, gravity, xi prior,
/// its sigma and random walk, track width, pixel noise) into `options`.
void applyRobotConfig(const RobotConfig& robot, EstimatorOptions& options);

/// The fixed calibration (T_I_O, T_I_C, the camera model) of the robot.
Calibration calibrationFromRobot(const RobotConfig& robot);

}  // namespace skidvio
