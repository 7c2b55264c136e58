#include "tools/doctor/uniform_signal.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace skidvio {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Calls f(a[i], b[i + lag]) for every pair where both are finite.
template <typename F>
void forEachPair(const std::vector<double>& a, const std::vector<double>& b, int lag, F f) {
  const long n_a = static_cast<long>(a.size());
  const long n_b = static_cast<long>(b.size());
  const long begin = std::max(0L, -static_cast<long>(lag));
  const long end = std::min(n_a, n_b - lag);
  for (long i = begin; i < end; ++i) {
    const double x = a[static_cast<std::size_t>(i)];
    const double y = b[static_cast<std::size_t>(i + lag)];
    if (std::isfinite(x) && std::isfinite(y)) f(x, y);
  }
}

}  // namespace

UniformSignal resampleLinear(const std::vector<double>& t_s, const std::vector<double>& values, double t0_s,
                             double dt_s, std::size_t count, double max_gap_s) {
  UniformSignal out;
  out.t0_s = t0_s;
  out.dt_s = dt_s;
  out.values.assign(count, kNaN);
  std::size_t j = 0;  // t_s[j] <= t < t_s[j + 1]
  for (std::size_t k = 0; k < count; ++k) {
    const double t = out.timeAt(k);
    if (t_s.empty() || t < t_s.front() || t > t_s.back()) continue;
    while (j + 1 < t_s.size() && t_s[j + 1] < t) ++j;
    if (j + 1 >= t_s.size()) {
      out.values[k] = values.back();  // t == t_s.back()
      continue;
    }
    const double span = t_s[j + 1] - t_s[j];
    if (span > max_gap_s) continue;
    const double s = (t - t_s[j]) / span;
    out.values[k] = values[j] + s * (values[j + 1] - values[j]);
  }
  return out;
}

void LinearResampler::add(double t_s, double value) {
  if (samples_ == 0) {
    // Before the first sample: missing. A grid point at it waits for the
    // second, as resampleLinear interpolates it between the first two.
    while (timeAt(values_.size()) < t_s) values_.push_back(kNaN);
  } else {
    // The points up to this sample lie between it and the previous one.
    const double span = t_s - last_t_s_;
    for (double t = timeAt(values_.size()); t <= t_s; t = timeAt(values_.size())) {
      if (span > max_gap_s_) {
        values_.push_back(kNaN);
        continue;
      }
      const double s = (t - last_t_s_) / span;
      values_.push_back(last_value_ + s * (value - last_value_));
    }
  }
  ++samples_;
  last_t_s_ = t_s;
  last_value_ = value;
}

std::vector<double> LinearResampler::take(std::size_t count) {
  // A single sample: the grid point at its time, if any, is that sample.
  if (samples_ == 1 && values_.size() < count && timeAt(values_.size()) == last_t_s_) values_.push_back(last_value_);
  values_.resize(count, kNaN);  // after the last sample: missing
  return std::move(values_);
}

std::vector<double> centredMovingAverage(const std::vector<double>& values, int window) {
  const int half = std::max(0, window / 2);
  const std::size_t n = values.size();
  // Prefix sums of the finite values and prefix counts of the missing ones.
  std::vector<double> sum(n + 1, 0.0);
  std::vector<std::size_t> missing(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const bool finite = std::isfinite(values[i]);
    sum[i + 1] = sum[i] + (finite ? values[i] : 0.0);
    missing[i + 1] = missing[i] + (finite ? 0 : 1);
  }
  std::vector<double> out(n, kNaN);
  const auto h = static_cast<std::size_t>(half);
  for (std::size_t i = h; i + h < n; ++i) {
    const std::size_t lo = i - h, hi = i + h + 1;
    if (missing[hi] != missing[lo]) continue;
    out[i] = (sum[hi] - sum[lo]) / static_cast<double>(hi - lo);
  }
  return out;
}

double correlationAtLag(const std::vector<double>& a, const std::vector<double>& b, int lag, std::size_t* count) {
  double n = 0, sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
  forEachPair(a, b, lag, [&](double x, double y) {
    n += 1;
    sx += x;
    sy += y;
    sxx += x * x;
    syy += y * y;
    sxy += x * y;
  });
  if (count != nullptr) *count = static_cast<std::size_t>(n);
  if (n < 3) return kNaN;
  const double cov = sxy - sx * sy / n;
  const double var_x = sxx - sx * sx / n;
  const double var_y = syy - sy * sy / n;
  if (var_x <= 0.0 || var_y <= 0.0) return kNaN;
  return cov / std::sqrt(var_x * var_y);
}

double gainAtLag(const std::vector<double>& a, const std::vector<double>& b, int lag) {
  double sxx = 0, sxy = 0;
  forEachPair(a, b, lag, [&](double x, double y) {
    sxx += x * x;
    sxy += x * y;
  });
  return sxx > 0.0 ? sxy / sxx : kNaN;
}

}  // namespace skidvio
