#pragma once
/// Filter initialization (issue 4): the IMU state at the first estimate time,
/// in the G frame of DESIGN.md section 1 (origin at O's position at start,
/// z up, yaw of O zero at start).
///
/// - From a still period: attitude from the mean specific force (gravity
///   direction), gyro bias from the mean gyro reading, zero velocity.
/// - From motion: the wheel speeds through the ICR model give O's velocity
///   and acceleration; the specific force minus that acceleration gives the
///   gravity direction; gyro bias unknown (larger initial sigma).
#include <vector>

#include "core/icr_model.h"
#include "core/pose.h"
#include "core/sensor_data.h"
#include "filter/imu_state.h"
#include "filter/still_detector.h"

namespace skidvio {

struct InitializerOptions {
  /// The estimator does not start while the mean |a_m| of the start window
  /// is off gravity by more than this fraction (a robot's mean acceleration
  /// over the window is a small part of g; a dead accelerometer or readings
  /// in g are not).
  static constexpr double kMaxGravityMismatch = 0.3;
  StillDetectorOptions still;
  double gravity = 9.81;          ///< m/s^2
  double sigma_roll_pitch = 0.01;  ///< rad, 1-sigma of the gravity-derived tilt
  double sigma_yaw = 1e-4;         ///< rad: yaw is 0 by definition of G
  double sigma_position = 1e-4;    ///< m: position is 0 by definition of G
  double sigma_velocity_still = 0.01;   ///< m/s
  double sigma_velocity_moving = 0.1;   ///< m/s
  double sigma_gyro_bias_still = 0.002;   ///< rad/s, after averaging a still window
  /// rad/s, unknown when starting in motion. 0.005 (0.3 deg/s): the turn-on
  /// bias of a MEMS gyro whose offset its driver or a calibration removed.
  /// The 0.02 it was let a real Husky (UM6, bias ~3e-4) take the wheels'
  /// track asymmetry for gyro bias: yaw sigma of radians, 59 m RMSE.
  double sigma_gyro_bias_moving = 0.005;
  double sigma_accel_bias = 0.05;  ///< m/s^2 (not separable from tilt at start)
};

struct InitialState {
  TimeNs t_ns = 0;
  ImuState imu;
  Mat15 P = Mat15::Identity();  ///< ImuErr order
  bool from_motion = false;
  StillStats stats;  ///< of the window used
};

/// R_G_O with zero yaw whose z axis (expressed in O) is up_O (not necessarily
/// normalized): the roll and pitch that make G's z axis point along up_O.
Mat3 zeroYawAttitudeFromUp(const Vec3& up_O);

/// Initializes at the last IMU sample of the window. `still` selects the
/// still-period formulas; callers usually pass detectStill(...).still.
/// T_I_O: odometer frame in the IMU frame; xi: the kinematic prior.
InitialState initializeState(const std::vector<ImuSample>& imu, const std::vector<WheelSample>& wheels,
                             const Pose& T_I_O, const Xi& xi, const InitializerOptions& options);

}  // namespace skidvio
