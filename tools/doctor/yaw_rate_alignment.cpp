#include "tools/doctor/yaw_rate_alignment.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "tools/doctor/sample_statistics.h"
#include "tools/doctor/uniform_signal.h"

namespace skidvio {
namespace {

/// The peak of the cross-correlation of `gyro` with `wheel` over lags
/// -max_lag .. max_lag grid steps, refined by a parabola through the peak
/// and its neighbours.
YawRateMatch bestMatch(const std::vector<double>& gyro, const std::vector<double>& wheel, int max_lag,
                       double dt_s) {
  std::vector<double> r(static_cast<std::size_t>(2 * max_lag + 1));
  for (int lag = -max_lag; lag <= max_lag; ++lag) {
    const double c = correlationAtLag(gyro, wheel, lag);
    r[static_cast<std::size_t>(lag + max_lag)] = std::isfinite(c) ? c : -2.0;
  }
  const auto peak = static_cast<std::size_t>(std::max_element(r.begin(), r.end()) - r.begin());
  YawRateMatch match;
  match.correlation = r[peak];
  double offset = 0.0;
  if (peak > 0 && peak + 1 < r.size()) {
    const double before = r[peak - 1], after = r[peak + 1];
    const double curvature = before - 2.0 * r[peak] + after;
    if (curvature < 0.0) {
      offset = std::clamp(0.5 * (before - after) / curvature, -0.5, 0.5);
      match.correlation = r[peak] - 0.25 * (before - after) * offset;
    }
  } else {
    match.lag_at_limit = true;
  }
  match.lag_s = (static_cast<double>(peak) - max_lag + offset) * dt_s;
  return match;
}

double unexplained(double r) { return 1.0 - r * r; }

}  // namespace

YawRateAlignment alignYawRates(const std::vector<ImuSample>& imu, const std::vector<WheelSample>& wheels,
                               const Vec3& yaw_axis_I, const Vec3& gyro_bias_I, double b_eff,
                               const YawRateAlignmentOptions& options) {
  if (imu.empty() || wheels.empty()) throw std::invalid_argument("alignYawRates: an empty stream");
  const TimeNs t_ref = imu.front().t_ns;
  std::vector<double> t_imu, gyro_yaw, t_wheel, wheel_yaw;
  for (const ImuSample& s : imu) {
    t_imu.push_back(toSeconds(s.t_ns - t_ref));
    gyro_yaw.push_back(yaw_axis_I.dot(s.w_m - gyro_bias_I));
  }
  for (const WheelSample& s : wheels) {
    t_wheel.push_back(toSeconds(s.t_ns - t_ref));
    wheel_yaw.push_back((s.v_right - s.v_left) / b_eff);
  }
  const double t0 = std::max(t_imu.front(), t_wheel.front());
  const double t1 = std::min(t_imu.back(), t_wheel.back());
  if (t1 - t0 < 4.0 * options.max_lag_s) {
    throw std::invalid_argument("imu0 and wheel0 overlap for less than " + std::to_string(4.0 * options.max_lag_s) +
                                " s: too short to align their yaw rates");
  }
  const double dt = 1.0 / options.grid_hz;
  const auto count = static_cast<std::size_t>((t1 - t0) * options.grid_hz) + 1;
  const std::vector<double> gyro = resampleLinear(t_imu, gyro_yaw, t0, dt, count, options.max_gap_s).values;
  const std::vector<double> wheel = resampleLinear(t_wheel, wheel_yaw, t0, dt, count, options.max_gap_s).values;
  const int max_lag = static_cast<int>(std::lround(options.max_lag_s * options.grid_hz));

  YawRateAlignment result;
  std::vector<double> both_gyro, both_wheel;
  for (std::size_t i = 0; i < count; ++i) {
    if (!std::isfinite(gyro[i]) || !std::isfinite(wheel[i])) continue;
    both_gyro.push_back(gyro[i]);
    both_wheel.push_back(wheel[i]);
  }
  result.grid_samples = both_gyro.size();
  result.gyro_yaw_rate_std = stdOf(both_gyro);
  result.wheel_yaw_rate_std = stdOf(both_wheel);

  result.raw = bestMatch(gyro, wheel, max_lag, dt);
  std::vector<std::vector<double>> averages;
  for (double window_s : options.smoothing_windows_s) {
    averages.push_back(centredMovingAverage(gyro, static_cast<int>(std::lround(window_s * options.grid_hz))));
    YawRateMatch match = bestMatch(averages.back(), wheel, max_lag, dt);
    match.smoothing_s = window_s;
    result.smoothed.push_back(match);
  }
  std::size_t best = result.smoothed.size();
  for (std::size_t k = 0; k < result.smoothed.size(); ++k) {
    if (best == result.smoothed.size() || result.smoothed[k].correlation > result.smoothed[best].correlation) best = k;
  }
  if (best < result.smoothed.size()) {
    const YawRateMatch& m = result.smoothed[best];
    if (m.correlation >= result.raw.correlation + options.smoothed_min_r_gain &&
        unexplained(m.correlation) <= options.smoothed_unexplained_ratio * unexplained(result.raw.correlation)) {
      result.smoothing = m;
    }
  }

  // The gain at the (sub-sample) lag: the wheels resampled at grid + lag, so
  // the two line up without rounding the lag to the grid.
  const YawRateMatch& fit = result.smoothing ? *result.smoothing : result.raw;
  std::vector<double> t_wheel_shifted(t_wheel);
  for (double& t : t_wheel_shifted) t -= fit.lag_s;
  const std::vector<double> wheel_aligned =
      resampleLinear(t_wheel_shifted, wheel_yaw, t0, dt, count, options.max_gap_s).values;
  const std::vector<double>& reference = result.smoothing ? averages[best] : gyro;
  result.gain = gainAtLag(reference, wheel_aligned, 0);
  return result;
}

}  // namespace skidvio
