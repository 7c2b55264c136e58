#pragma once
/// The IMU's white-noise densities as measured on a dataset (docs/doctor.md
/// "IMU noise"): at rest, from the spread of the samples in the still
/// periods, and in motion, from the residual about a short moving average
/// (vibration raises it). A sample's standard deviation sigma at spacing dt
/// is a density of sigma * sqrt(dt), the unit of Kalibr's
/// *_noise_density (rad/s/sqrt(Hz), m/s^2/sqrt(Hz)).
#include <cstddef>
#include <vector>

#include "core/sensor_data.h"
#include "tools/doctor/allan_deviation.h"
#include "tools/doctor/still_periods.h"

namespace skidvio {

struct ImuRestNoise {
  std::size_t samples = 0;       ///< IMU samples in the still periods (0: none)
  double duration_s = 0.0;       ///< total still time
  Vec3 gyro_density = Vec3::Zero();   ///< rad/s/sqrt(Hz), per axis
  Vec3 accel_density = Vec3::Zero();  ///< m/s^2/sqrt(Hz), per axis
  Vec3 gyro_bias = Vec3::Zero();      ///< rad/s, mean gyro at rest (frame I)
  Vec3 mean_accel = Vec3::Zero();     ///< m/s^2, mean specific force at rest (frame I)
  /// rad/s, largest distance of one still period's mean gyro from gyro_bias
  /// (the bias moving between stops; 0 with one period).
  double gyro_bias_spread = 0.0;
  /// Per axis, the largest |autocorrelation| at lags 2..kWhitenessLags of the
  /// samples about their period's mean (pooled over the periods): near 0 for
  /// white noise; large for a vibration or rocking, which is motion, not
  /// sensor noise. Its lag is the period of that vibration in samples. Lag 1
  /// is left out: a sensor's own output filter correlates neighbours.
  Vec3 gyro_autocorrelation = Vec3::Zero();
  Vec3 accel_autocorrelation = Vec3::Zero();
  Eigen::Vector3i gyro_autocorrelation_lag = Eigen::Vector3i::Zero();
  Eigen::Vector3i accel_autocorrelation_lag = Eigen::Vector3i::Zero();
};

constexpr int kWhitenessLags = 10;

/// Pooled over `periods`: each period's samples about its own mean, so a
/// bias that differs between stops does not count as noise. dt_s is the
/// IMU's median spacing.
ImuRestNoise measureRestNoise(const std::vector<ImuSample>& imu, const std::vector<StillPeriod>& periods, double dt_s);

struct ImuMotionNoise {
  std::size_t samples = 0;            ///< residuals used (samples outside the still periods)
  int window = 0;                     ///< samples of the moving average
  Vec3 gyro_density = Vec3::Zero();   ///< rad/s/sqrt(Hz), per axis
  Vec3 accel_density = Vec3::Zero();  ///< m/s^2/sqrt(Hz), per axis
};

/// Residual of each sample outside the still periods about the centred moving
/// average of about window_s (odd, >= 5 samples), over windows without gaps;
/// the variance is divided by (1 - 1/window), the share of white noise that
/// such a residual keeps, so white noise reads its own density.
ImuMotionNoise measureMotionNoise(const std::vector<ImuSample>& imu, const std::vector<StillPeriod>& periods,
                                  double dt_s, double window_s = 0.2);

/// Allan deviations of the gyro and the accelerometer over one still period.
struct ImuAllanDeviation {
  StillPeriod period;
  AllanCurve gyro;    ///< rad/s
  AllanCurve accel;   ///< m/s^2
  Vec3 gyro_density = Vec3::Zero();   ///< rad/s/sqrt(Hz): the curve at tau = 1 s (NaN when the period is shorter than 2 s)
  Vec3 accel_density = Vec3::Zero();  ///< m/s^2/sqrt(Hz)
};

/// Over the samples of `period`, at tau = dt .. half its length.
ImuAllanDeviation measureAllanDeviation(const std::vector<ImuSample>& imu, const StillPeriod& period, double dt_s);

}  // namespace skidvio
