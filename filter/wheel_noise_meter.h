#pragma once
/// The white-noise density of the wheel speeds, measured in the stream:
/// the robust spread of their second differences, which cancel the motion
/// (a speed that changes linearly over three samples) and leave the noise.
///
/// For white noise of density d (per-sample std d / sqrt(h) at spacing h) the
/// second difference e = o[i+1] - 2 o[i] + o[i-1] has std sqrt(6) d / sqrt(h),
/// so z = |e| sqrt(h / 6) has the median 0.6745 d. Smoothed speeds (a
/// controller's moving average) have almost none: what their error is, is
/// not white. The odometry update's common-mode compensation needs the white
/// part (common_mode_speed_bias.h), not a density raised to cover the rest.
#include <array>
#include <optional>

#include "core/sensor_data.h"

namespace skidvio {

class WheelNoiseMeter {
 public:
  /// Second differences kept, both tracks together (the last kWindow / 2 triples).
  static constexpr int kWindow = 256;
  /// No estimate from fewer.
  static constexpr int kMinCount = 32;

  /// Samples in time order; a triple whose two spacings differ by more than
  /// 20 % (a gap, jitter) is not used.
  void add(const WheelSample& sample);
  /// m/s/sqrt(Hz); nullopt before kMinCount differences.
  std::optional<double> density() const;

 private:
  std::array<double, kWindow> z_{};
  int count_ = 0, next_ = 0;
  std::optional<WheelSample> previous_, before_previous_;
};

}  // namespace skidvio
