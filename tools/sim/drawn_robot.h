#pragma once
/// A robot drawn from a seed (`montecarlo --robots drawn`, `simulate
/// --robot-draw`; docs/simulator.md "Drawn robots"): IMU grade and rate, wheel
/// rate and smoothing, camera intrinsics and mounting, and how wrong the
/// estimator's nominal track width is. Each seed gets its own robot from its
/// own generator, separate from the scenario's streams, so the terrain, path
/// and noise streams of seed N are the ones of the fixed robot.
///
/// A drawn robot is applied to three things: the robot the simulator uses
/// (simulatedRobot: the truth), the simulator options (applyDrawnRobot: the
/// alphas and the wheel smoothing), and the config the estimator gets
/// (estimatorConfig: the truth except a wrong nominal track width).
#include <cstdint>
#include <string>

#include "core/config_file.h"
#include "core/types.h"
#include "tools/sim/simulator_options.h"

namespace skidvio::sim {

/// What was drawn, with the ranges of drawRobot.
struct DrawnRobot {
  std::uint64_t seed = 0;
  double imu_noise_factor = 1.0;   ///< times every IMU density of the base config, log-uniform [1, 30]
  double imu_rate_hz = 200.0;      ///< one of 50, 100, 200, 400
  double wheel_rate_hz = 100.0;    ///< log-uniform [10, 100], an integer
  double wheel_smoothing_s = 0.0;  ///< moving-average window; 0 with probability 1/2, else uniform [0, 1]
  double focal_px = 380.0;         ///< fx = fy, uniform [300, 500]
  Vec2 principal_offset_px = Vec2::Zero();  ///< from the image centre, each uniform [-10, 10]
  Vec3 p_O_C = Vec3(0.25, 0.0, 0.30);       ///< camera in O: forward [0.1, 0.4], 0, up [0.2, 0.5] m
  double camera_pitch_down_deg = 0.0;       ///< uniform [0, 15]
  double camera_yaw_deg = 0.0;              ///< uniform [-5, 5], positive left
  double camera_roll_deg = 0.0;             ///< uniform [-3, 3], about the optical axis
  double track_width_error = 1.0;  ///< nominal (estimator's) / true track width, uniform [0.8, 1.2]
  double alpha_scale = 1.0;        ///< times the true alphas of every terrain, uniform [0.8, 1.0]
  /// How far the camera's clock lags the IMU's, uniform [0, 0.05] s (not told to the estimator).
  double camera_clock_offset_s = 0.0;
};

/// The robot of `seed`: the same seed, the same robot. Values are made from
/// the generator's raw 64-bit output, not std:: distributions, so they do not
/// depend on the standard library.
DrawnRobot drawRobot(std::uint64_t seed);

/// R_O_C of the drawn mounting: the forward-looking camera (z forward, x right,
/// y down) turned by yaw about O's z, then pitched down, then rolled about its
/// optical axis.
Mat3 drawnCameraRotation(const DrawnRobot& drawn);

/// The true robot: `base` (config/sim_robot.yaml) with the IMU densities and
/// bias random walks times imu_noise_factor, the drawn IMU and wheel rates,
/// fx = fy = focal_px, the principal point at the image centre plus the
/// offset, and T_I_C = T_I_O * T_O_C from the drawn mounting (T_I_O as in
/// base). Kinematics stay base's: its track width is the true one. Returned
/// as config.yaml gives it back (estimatorConfig written and read), so that
/// `simulate --config DIR/config.yaml --scenario-file DIR/simulator.yaml`
/// reproduces a drawn robot's dataset byte for byte.
RobotConfig simulatedRobot(const RobotConfig& base, const DrawnRobot& drawn);

/// `options` with the drawn alpha_scale, wheel smoothing and camera clock offset.
SimulatorOptions applyDrawnRobot(SimulatorOptions options, const DrawnRobot& drawn);

/// The nominal track width the estimator is told, m: base's times track_width_error.
double nominalTrackWidth(const RobotConfig& base, const DrawnRobot& drawn);

/// The config written for the estimator (dataset config.yaml): the true robot
/// (the IMU grade, rates and camera stated honestly) except kinematics:
/// track_width = nominalTrackWidth and xi_prior = base's prior with Y_l, Y_r
/// scaled by track_width_error (the same Y / b skid factor as base's).
/// Nothing tells the estimator about the wheel smoothing or the camera's clock.
SkidvioConfig estimatorConfig(const SkidvioConfig& base, const DrawnRobot& drawn);

/// The text of truth/robot.yaml: every drawn value, the true and the nominal
/// track width, the wheel lag (half the window) and the resulting T_I_C.
std::string drawnRobotYaml(const RobotConfig& base, const DrawnRobot& drawn);

}  // namespace skidvio::sim
