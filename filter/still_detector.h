#pragma once
/// Decides whether the robot stands still over a window of samples: both
/// wheels near zero and the IMU quiet. Used by the static initializer and the
/// zero-velocity update (DESIGN.md section 5).
#include <vector>

#include "core/sensor_data.h"

namespace skidvio {

/// The IMU tests are scaled by the configured white-noise densities and the
/// window's measured sample spacing (sigma per sample = density / sqrt(dt)),
/// so an IMU 30x noisier than another, stated so in its config, is still
/// seen at rest; each has a floor (the max_* keys) so that a vibration line
/// (an idling engine, a rocking chassis: the Husky bag rocks at 6 Hz,
/// +-0.035 rad/s, on one axis) does not veto rest. The wheels rule out any
/// motion slower than those floors.
struct StillDetectorOptions {
  double max_wheel_speed = 0.02;   ///< m/s, |mean speed| of each track over the window
  /// Configured white-noise densities (imu.*_noise_density); 0 = floors only.
  double gyro_noise_density = 0.0;   ///< rad/s/sqrt(Hz)
  double accel_noise_density = 0.0;  ///< m/s^2/sqrt(Hz)
  /// Per-axis gyro std and std of |a_m| over the window: at most noise_factor
  /// times the white noise's per-sample sigma, or the floors below.
  double noise_factor = 3.0;
  /// A single reading's |w_m - mean(w_m)|: at most spike_factor sigmas, or
  /// max_gyro_norm (a jolt or a turn, not noise).
  double spike_factor = 6.0;
  double max_gyro_std = 0.03;      ///< rad/s, floor of the per-axis gyro std test
  double max_gyro_norm = 0.1;      ///< rad/s, floor of the single-reading test (bias-free)
  double max_accel_std = 0.1;      ///< m/s^2, floor of the std of |a_m| test
  /// The trailing part of the window that must be still too (s): a window
  /// mean lags the start of motion (the robot may already roll at 0.1 m/s
  /// while the 0.5 s mean is under max_wheel_speed), and a zero-velocity
  /// update then is wrong and overconfident. Over this part, each track's mean
  /// speed must stay under max_wheel_speed * sqrt(window / recent) (the same
  /// false-alarm rate for white encoder noise) and the mean accelerometer
  /// vector within max_accel_std of the window's mean (a start of motion
  /// barely changes |a_m|). 0 disables.
  double recent_s = 0.1;
};

/// Statistics of a window, so callers can report why it was (not) still.
struct StillStats {
  bool still = false;
  int imu_samples = 0;
  int wheel_samples = 0;
  double max_wheel_speed = 0.0;  ///< m/s, larger |mean speed| of the two tracks
  double max_gyro_dev = 0.0;     ///< rad/s from the window mean, largest single reading
  double max_gyro_axis_std = 0.0;  ///< rad/s, largest per-axis std over the window
  double gyro_sigma = 0.0;       ///< rad/s, white-noise sigma per sample the tests scaled by (0: floors only)
  double accel_sigma = 0.0;      ///< m/s^2, the same for the accelerometer
  double accel_norm_std = 0.0;   ///< m/s^2
  double recent_wheel_speed = 0.0;  ///< m/s, larger |mean speed| of the two tracks over the trailing part
  double recent_accel_change = 0.0; ///< m/s^2, |mean a_m of the trailing part - mean a_m of the window|
  Vec3 mean_w_m = Vec3::Zero();
  Vec3 mean_a_m = Vec3::Zero();
};

/// Needs at least 2 IMU samples and 1 wheel sample, else not still.
StillStats detectStill(const std::vector<ImuSample>& imu, const std::vector<WheelSample>& wheels,
                       const StillDetectorOptions& options);

}  // namespace skidvio
