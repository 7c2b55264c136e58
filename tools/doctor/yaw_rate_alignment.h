#pragma once
/// The gyro's yaw rate against the wheels' (docs/doctor.md "Yaw rate"): both
/// resampled on a common grid, the time offset from the normalized
/// cross-correlation (refined below a grid step by a parabola through the
/// peak), the gain of the wheels over the gyro (the effective track), and
/// whether the wheel stream is a smoothed controller estimate rather than
/// raw encoder speed (it then matches a moving average of the gyro better
/// than the gyro itself).
#include <optional>
#include <vector>

#include "core/sample_source.h"
#include "core/sensor_data.h"

namespace skidvio {

struct YawRateAlignmentOptions {
  double grid_hz = 50.0;   ///< common grid of both signals
  double max_lag_s = 1.0;  ///< lags searched: -max_lag_s .. +max_lag_s
  double max_gap_s = 0.5;  ///< no interpolation across longer gaps of either stream
  /// Lengths of the gyro moving averages the wheel stream is compared with, s.
  std::vector<double> smoothing_windows_s = {0.1, 0.2, 0.3, 0.5, 0.75, 1.0, 1.5, 2.0};
  /// A moving average "fits clearly better" when it leaves at most this share
  /// of the raw gyro's unexplained variance (1 - r^2) and raises r by at least min_gain_r.
  double smoothed_unexplained_ratio = 0.7;
  double smoothed_min_r_gain = 0.01;
};

/// The best match of the wheel yaw rate with one version of the gyro's.
struct YawRateMatch {
  double smoothing_s = 0.0;  ///< moving-average length of the gyro (0: raw)
  double lag_s = 0.0;        ///< wheel(t + lag_s) matches gyro(t): the wheels lag by lag_s
  double correlation = 0.0;  ///< normalized cross-correlation at lag_s
  bool lag_at_limit = false; ///< the peak is at the edge of the searched lags
};

struct YawRateAlignment {
  std::size_t grid_samples = 0;      ///< grid points where both signals exist
  double gyro_yaw_rate_std = 0.0;    ///< rad/s: how much the robot turned
  double wheel_yaw_rate_std = 0.0;   ///< rad/s
  YawRateMatch raw;                  ///< against the raw gyro
  std::vector<YawRateMatch> smoothed;  ///< against each moving average, in the options' order
  std::optional<YawRateMatch> smoothing;  ///< the moving average that fits clearly better, if any
  /// Least-squares gain of the wheel yaw rate over the gyro's (at the lag,
  /// against the matching moving average when the stream looks smoothed):
  /// the true effective track is b_eff * gain.
  double gain = 0.0;

  /// wheels.time_offset_s: seconds to add to the wheel stamps to put them on the IMU clock.
  double suggestedTimeOffsetS() const { return -raw.lag_s; }
};

/// gyro yaw rate = yaw_axis_I . (w_m - gyro_bias_I) (yaw_axis_I: O's z in I,
/// unit); wheel yaw rate = (v_right - v_left) / b_eff. Throws
/// std::invalid_argument when the streams overlap by less than 4 max_lag_s.
YawRateAlignment alignYawRates(const std::vector<ImuSample>& imu, const std::vector<WheelSample>& wheels,
                               const Vec3& yaw_axis_I, const Vec3& gyro_bias_I, double b_eff,
                               const YawRateAlignmentOptions& options = {});

/// The same from streams read once (a run's IMU and wheel files: only the
/// grids are held), without the gain (0: it needs the wheels a second time).
YawRateAlignment alignYawRates(SampleSource<ImuSample> imu, SampleSource<WheelSample> wheels, const Vec3& yaw_axis_I,
                               const Vec3& gyro_bias_I, double b_eff, const YawRateAlignmentOptions& options = {});

}  // namespace skidvio
