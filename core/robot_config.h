#pragma once
/// The robot's sensors, kinematics and extrinsics as the config file states
/// them (docs/config.md lists every key with its unit, default and range).
///
/// Each options struct carries its defaults in-class; its read function
/// leaves a field untouched when its key is absent. Keys whose value depends
/// on the particular robot (track width, camera intrinsics, extrinsics) have
/// no usable default and are required in the file.
#include <cmath>

#include "core/camera_intrinsics.h"
#include "core/config_reader.h"
#include "core/icr_model.h"
#include "core/pose.h"
#include "core/types.h"

namespace skidvio {

/// IMU rate and noise (DESIGN.md section 2), with Kalibr's imu.yaml names.
/// Defaults: a Bosch BMI160 at 200 Hz (the paper's robot); white-noise
/// densities from its datasheet, bias random walks (not in the datasheet)
/// of the usual MEMS order.
struct ImuOptions {
  double rate_hz = 200.0;                              ///< Hz
  double gyroscope_noise_density = 1.2217e-4;          ///< rad/s/sqrt(Hz) (0.007 deg/s/sqrt(Hz))
  double gyroscope_random_walk = 2.0e-5;               ///< rad/s^2/sqrt(Hz)
  double accelerometer_noise_density = 1.7652e-3;      ///< m/s^2/sqrt(Hz) (180 ug/sqrt(Hz))
  double accelerometer_random_walk = 3.0e-3;           ///< m/s^3/sqrt(Hz)
  double gravity_magnitude = 9.81;                     ///< m/s^2, |g_G|
};

/// Wheel-encoder track speeds o_l, o_r (m/s, DESIGN.md section 2).
/// The noise is a continuous-time white-noise density, like the IMU's, so it
/// does not change with the rate: the standard deviation of one sample is
/// speed_noise_density * sqrt(rate_hz) (speedSigmaPerSample).
struct WheelOptions {
  double rate_hz = 100.0;              ///< Hz
  double speed_noise_density = 5e-3;   ///< m/s/sqrt(Hz) (0.05 m/s per sample at 100 Hz)
  /// Added to every wheel stamp to put it on the IMU's clock (s): a wheel
  /// stream that lags the gyro by 0.4 s (smoothed controller odometry) has
  /// -0.4. `skidvio doctor` measures it from the yaw rates.
  double time_offset_s = 0.0;
  /// A dataset run (run, compare, montecarlo; not the live node) measures the
  /// offset from the yaw rates before it starts and, when the measurement is
  /// reliable and clearly differs, uses it instead of time_offset_s (docs/config.md).
  bool time_offset_from_data = true;

  /// Standard deviation of one speed sample, m/s.
  double speedSigmaPerSample() const { return speed_noise_density * std::sqrt(rate_hz); }
};

/// ICR kinematics (DESIGN.md section 3): geometry, and the prior and random
/// walk of xi = [X_v, Y_l, Y_r, alpha_l, alpha_r] (m, m, m, -, -).
struct KinematicsOptions {
  double track_width = 0.0;   ///< m, geometric distance between the tracks (b); required
  double wheel_radius = 0.0;  ///< m, informational (speeds arrive in m/s); 0 = not given
  /// Prior mean of xi. When absent from the file: differentialDriveXi(track_width).
  Xi xi_prior = Xi::Zero();
  /// Prior standard deviation of xi (m, m, m, -, -).
  Vec5 xi_prior_sigma = (Vec5() << 0.05, 0.10, 0.10, 0.10, 0.10).finished();
  /// Random-walk density of xi: m/sqrt(s) for X_v, Y_l, Y_r; 1/sqrt(s) for alpha.
  Vec5 xi_random_walk = (Vec5() << 1e-3, 2e-3, 2e-3, 4e-3, 4e-3).finished();
};

/// One pinhole camera, as Kalibr's camchain.yaml describes it.
struct CameraOptions {
  CameraIntrinsics intrinsics;  ///< required: distortion_model, intrinsics, distortion_coeffs, resolution
  /// Camera frame C in the IMU frame I (p_I = T_I_C * p_C). The file holds
  /// Kalibr's T_cam_imu = T_C_I; it is inverted once, at load.
  Pose T_I_C;
  double rate_hz = 10.0;           ///< Hz
  double pixel_noise_sigma = 1.0;  ///< px, standard deviation of a feature's u and v
  /// Added to every frame stamp to put it on the IMU's clock (s); Kalibr's
  /// timeshift_cam_imu (t_imu = t_cam + shift).
  double time_offset_s = 0.0;
};

/// Everything about the robot.
struct RobotConfig {
  ImuOptions imu;
  WheelOptions wheels;
  KinematicsOptions kinematics;
  CameraOptions camera;
  /// Odometer frame O (robot base, DESIGN.md section 1) in the IMU frame I:
  /// p_I = T_I_O * p_O. Required.
  Pose T_I_O;
};

/// Names of DistortionModel in config files (Kalibr's; `equi` is an alias).
const EnumNames<DistortionModel>& distortionModelNames();

/// Section readers (`in` is the section: `imu:`, `wheels:`, ...) and writers.
void readImuOptions(ConfigReader& in, ImuOptions& imu);
void writeImuOptions(ConfigWriter& out, const ImuOptions& imu);
void readWheelOptions(ConfigReader& in, WheelOptions& wheels);
void writeWheelOptions(ConfigWriter& out, const WheelOptions& wheels);
/// Validates xi_prior with xiProblem (icr_model.h).
void readKinematicsOptions(ConfigReader& in, KinematicsOptions& kinematics);
void writeKinematicsOptions(ConfigWriter& out, const KinematicsOptions& kinematics);
/// Converts Kalibr's T_cam_imu to T_I_C; validates the intrinsics with
/// cameraIntrinsicsProblem (camera_model.h).
void readCameraOptions(ConfigReader& in, CameraOptions& camera);
void writeCameraOptions(ConfigWriter& out, const CameraOptions& camera);

/// Reads the robot's top-level keys from the root of a config: the sections
/// imu, wheels, kinematics, camera and the transform T_I_O.
void readRobotConfig(ConfigReader& root, RobotConfig& robot);
void writeRobotConfig(ConfigWriter& root, const RobotConfig& robot);

}  // namespace skidvio
