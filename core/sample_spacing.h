#pragma once
/// The spacing of a sensor stream's samples as the data shows it: the median
/// of the last kWindow intervals. Every limit that depends on sampling (an
/// IMU gap, a wheel gap, the still and initialization windows) is a multiple
/// of it, so a 30 Hz IMU or 10 Hz controller odometry is not taken as a
/// stream with gaps because the config was written for 200 Hz (docs/config.md
/// "Limits from the data"). Fixed storage: nothing grows with the run.
#include <array>
#include <cstddef>

#include "core/types.h"

namespace skidvio {

class SampleSpacing {
 public:
  static constexpr std::size_t kWindow = 63;  ///< intervals in the running median (odd)
  static constexpr std::size_t kMinIntervals = 8;  ///< before this many, the configured rate is used

  /// configured_rate_hz: the config's rate_hz, the answer until the data has
  /// kMinIntervals intervals.
  explicit SampleSpacing(double configured_rate_hz);

  /// A sample at t_ns; stamps must increase (the estimator drops others first).
  /// True when spacingS() or measured() changed, so callers redo what
  /// depends on them only then (at most every 8 samples), not per sample.
  bool add(TimeNs t_ns);
  /// Median interval of the recent samples (s), or 1 / configured rate before
  /// kMinIntervals intervals.
  double spacingS() const { return spacing_s_; }
  bool measured() const { return count_ >= kMinIntervals; }
  double configuredRateHz() const { return configured_rate_hz_; }
  /// |measured rate / configured rate - 1| (0 before measured()).
  double rateMismatch() const;

 private:
  double configured_rate_hz_;
  double spacing_s_;
  std::array<double, kWindow> intervals_{};
  std::size_t count_ = 0;  ///< intervals stored, at most kWindow
  std::size_t next_ = 0;   ///< ring position of the next interval
  std::size_t since_median_ = 0;
  TimeNs last_ns_ = 0;
  bool has_last_ = false;
};

}  // namespace skidvio
