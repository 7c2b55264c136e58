#include "tools/doctor/imu_noise.h"

#include <algorithm>
#include <cmath>

namespace skidvio {
namespace {

/// Running sums of one set of 3-vectors.
struct VectorMoments {
  double n = 0;
  Vec3 sum = Vec3::Zero();
  Vec3 sum_sq = Vec3::Zero();

  void add(const Vec3& v) {
    n += 1;
    sum += v;
    sum_sq += v.cwiseProduct(v);
  }
  Vec3 mean() const { return n > 0 ? Vec3(sum / n) : Vec3::Zero(); }
  /// Sum of squared deviations from the mean, per axis.
  Vec3 squaredDeviations() const { return n > 0 ? Vec3(sum_sq - sum.cwiseProduct(sum) / n) : Vec3::Zero(); }
};

/// Sums of products of the samples (about `mean`) with the sample `lag` later, per axis.
Vec3 laggedProducts(const std::vector<Vec3>& samples, const Vec3& mean, std::size_t lag) {
  Vec3 sum = Vec3::Zero();
  for (std::size_t i = 0; i + lag < samples.size(); ++i) sum += (samples[i] - mean).cwiseProduct(samples[i + lag] - mean);
  return sum;
}

/// Largest |autocorrelation| per axis over lags 2..kWhitenessLags and its lag,
/// from lagged sums pooled over periods (lagged[0] is the lag-0 sum).
void strongestAutocorrelation(const std::vector<Vec3>& lagged, Vec3& value, Eigen::Vector3i& lag) {
  for (int axis = 0; axis < 3; ++axis) {
    value[axis] = 0.0;
    lag[axis] = 0;
    if (lagged[0][axis] <= 0.0) continue;
    for (int k = 2; k <= kWhitenessLags; ++k) {
      const double r = lagged[static_cast<std::size_t>(k)][axis] / lagged[0][axis];
      if (std::abs(r) > std::abs(value[axis])) value[axis] = r, lag[axis] = k;
    }
  }
}

}  // namespace

ImuRestNoise measureRestNoise(const std::vector<ImuSample>& imu, const std::vector<StillPeriod>& periods, double dt_s) {
  ImuRestNoise noise;
  Vec3 gyro_ss = Vec3::Zero(), accel_ss = Vec3::Zero();
  Vec3 gyro_sum = Vec3::Zero(), accel_sum = Vec3::Zero();
  double dof = 0;
  std::vector<Vec3> period_gyro_means;
  std::vector<Vec3> gyro_lagged(kWhitenessLags + 1, Vec3::Zero()), accel_lagged(kWhitenessLags + 1, Vec3::Zero());
  for (const StillPeriod& period : periods) {
    VectorMoments gyro, accel;
    std::vector<Vec3> gyro_samples, accel_samples;
    for (const ImuSample& s : imu) {
      if (!period.contains(s.t_ns)) continue;
      gyro.add(s.w_m);
      accel.add(s.a_m);
      gyro_samples.push_back(s.w_m);
      accel_samples.push_back(s.a_m);
    }
    if (gyro.n < 2) continue;
    for (std::size_t k = 0; k <= kWhitenessLags; ++k) {
      gyro_lagged[k] += laggedProducts(gyro_samples, gyro.mean(), k);
      accel_lagged[k] += laggedProducts(accel_samples, accel.mean(), k);
    }
    noise.samples += static_cast<std::size_t>(gyro.n);
    noise.duration_s += period.durationS();
    gyro_ss += gyro.squaredDeviations();
    accel_ss += accel.squaredDeviations();
    gyro_sum += gyro.sum;
    accel_sum += accel.sum;
    dof += gyro.n - 1;
    period_gyro_means.push_back(gyro.mean());
  }
  if (noise.samples == 0) return noise;
  const double n = static_cast<double>(noise.samples);
  noise.gyro_bias = gyro_sum / n;
  noise.mean_accel = accel_sum / n;
  noise.gyro_density = (gyro_ss / dof).cwiseMax(0.0).cwiseSqrt() * std::sqrt(dt_s);
  noise.accel_density = (accel_ss / dof).cwiseMax(0.0).cwiseSqrt() * std::sqrt(dt_s);
  strongestAutocorrelation(gyro_lagged, noise.gyro_autocorrelation, noise.gyro_autocorrelation_lag);
  strongestAutocorrelation(accel_lagged, noise.accel_autocorrelation, noise.accel_autocorrelation_lag);
  for (const Vec3& m : period_gyro_means) {
    noise.gyro_bias_spread = std::max(noise.gyro_bias_spread, (m - noise.gyro_bias).norm());
  }
  return noise;
}

ImuMotionNoise measureMotionNoise(const std::vector<ImuSample>& imu, const std::vector<StillPeriod>& periods,
                                  double dt_s, double window_s) {
  ImuMotionNoise noise;
  int window = static_cast<int>(std::lround(window_s / dt_s));
  window = std::max(5, window | 1);  // odd
  noise.window = window;
  const std::size_t half = static_cast<std::size_t>(window / 2);
  if (imu.size() < static_cast<std::size_t>(window)) return noise;
  // A window spanning a gap would see the motion across the gap as noise.
  const TimeNs max_span_ns = fromSeconds(1.5 * dt_s * (window - 1));

  Vec3 gyro_sum = Vec3::Zero(), accel_sum = Vec3::Zero();
  for (std::size_t i = 0; i < static_cast<std::size_t>(window); ++i) {
    gyro_sum += imu[i].w_m;
    accel_sum += imu[i].a_m;
  }
  VectorMoments gyro_residual, accel_residual;
  for (std::size_t centre = half;; ++centre) {
    const std::size_t lo = centre - half, hi = centre + half;  // inclusive
    if (imu[hi].t_ns - imu[lo].t_ns <= max_span_ns && !inStillPeriod(periods, imu[centre].t_ns)) {
      gyro_residual.add(imu[centre].w_m - gyro_sum / window);
      accel_residual.add(imu[centre].a_m - accel_sum / window);
    }
    if (hi + 1 >= imu.size()) break;
    gyro_sum += imu[hi + 1].w_m - imu[lo].w_m;
    accel_sum += imu[hi + 1].a_m - imu[lo].a_m;
  }
  noise.samples = static_cast<std::size_t>(gyro_residual.n);
  if (gyro_residual.n < 2) return noise;
  // The residual of white noise about a centred mean of w samples keeps (1 - 1/w) of its variance.
  const double kept = 1.0 - 1.0 / window;
  const double dof = gyro_residual.n - 1;
  noise.gyro_density = (gyro_residual.squaredDeviations() / (dof * kept)).cwiseMax(0.0).cwiseSqrt() * std::sqrt(dt_s);
  noise.accel_density =
      (accel_residual.squaredDeviations() / (dof * kept)).cwiseMax(0.0).cwiseSqrt() * std::sqrt(dt_s);
  return noise;
}

ImuAllanDeviation measureAllanDeviation(const std::vector<ImuSample>& imu, const StillPeriod& period, double dt_s) {
  ImuAllanDeviation allan;
  allan.period = period;
  std::vector<Vec3> gyro, accel;
  for (const ImuSample& s : imu) {
    if (!period.contains(s.t_ns)) continue;
    gyro.push_back(s.w_m);
    accel.push_back(s.a_m);
  }
  allan.gyro = overlappingAllanDeviation(gyro, dt_s);
  allan.accel = overlappingAllanDeviation(accel, dt_s);
  for (int axis = 0; axis < 3; ++axis) {
    allan.gyro_density[axis] = allanDeviationAt(allan.gyro, axis, 1.0);
    allan.accel_density[axis] = allanDeviationAt(allan.accel, axis, 1.0);
  }
  return allan;
}

}  // namespace skidvio
