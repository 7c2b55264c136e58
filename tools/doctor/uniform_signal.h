#pragma once
/// A scalar signal on a uniform time grid, and the operations the doctor's
/// comparisons of two streams need (docs/doctor.md "Yaw rate"): linear
/// resampling of irregular samples, a centred moving average, and the
/// correlation at a lag. Missing values (outside the data, across a gap) are
/// NaN and are skipped by every operation.
#include <cstddef>
#include <vector>

namespace skidvio {

struct UniformSignal {
  double t0_s = 0.0;  ///< time of values[0], s (on the caller's time origin)
  double dt_s = 0.0;  ///< grid spacing, s
  std::vector<double> values;

  double timeAt(std::size_t i) const { return t0_s + dt_s * static_cast<double>(i); }
};

/// `values` (at the strictly increasing times `t_s`) linearly interpolated at
/// t0_s + k dt_s, k = 0..count-1. NaN outside [t_s.front(), t_s.back()] and
/// between two samples more than max_gap_s apart.
UniformSignal resampleLinear(const std::vector<double>& t_s, const std::vector<double>& values, double t0_s,
                             double dt_s, std::size_t count, double max_gap_s);

/// resampleLinear on a stream: the samples come one at a time, in strictly
/// increasing time, and only the grid is kept (a run's 2-hour IMU stream is
/// 1.3 M samples, its 50 Hz grid 0.33 M values). take(count) is
/// resampleLinear(all t_s, all values, t0_s, dt_s, count, max_gap_s).values,
/// value for value.
class LinearResampler {
 public:
  LinearResampler(double t0_s, double dt_s, double max_gap_s) : t0_s_(t0_s), dt_s_(dt_s), max_gap_s_(max_gap_s) {}

  void add(double t_s, double value);
  /// The grid values t0_s + k dt_s, k = 0..count-1.
  std::vector<double> take(std::size_t count);

 private:
  double timeAt(std::size_t k) const { return t0_s_ + dt_s_ * static_cast<double>(k); }

  double t0_s_, dt_s_, max_gap_s_;
  std::size_t samples_ = 0;
  double last_t_s_ = 0.0, last_value_ = 0.0;
  std::vector<double> values_;  ///< the grid up to the last sample's time (the first's needs the second)
};

/// The mean of the `window` samples centred on each sample (window odd, >= 1;
/// an even window is made odd by adding one). NaN where the window reaches
/// past either end or holds a NaN.
std::vector<double> centredMovingAverage(const std::vector<double>& values, int window);

/// Pearson correlation of a[i] with b[i + lag] over the i where both exist
/// and are finite; `count` (optional) receives the number of pairs. NaN with
/// fewer than 3 pairs or a constant side.
double correlationAtLag(const std::vector<double>& a, const std::vector<double>& b, int lag,
                        std::size_t* count = nullptr);

/// The least-squares gain g of b[i + lag] ~ g * a[i] through the origin, over
/// the same pairs as correlationAtLag; NaN when a is zero on all of them.
double gainAtLag(const std::vector<double>& a, const std::vector<double>& b, int lag);

}  // namespace skidvio
