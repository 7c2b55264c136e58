#include "tools/doctor/yaw_rate_alignment.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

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

/// Both yaw rates on the common grid from t0_s (the later of the two first
/// samples) to the earlier of the two last, times in s after the first IMU
/// stamp. Each stream is read once; only the grids are kept.
struct YawRateGrids {
  TimeNs t_ref_ns = 0;  ///< the first IMU stamp: time 0
  double t0_s = 0.0, dt_s = 0.0;
  std::vector<double> gyro, wheel;
};

YawRateGrids resampleYawRates(SampleSource<ImuSample> imu, SampleSource<WheelSample> wheels, const Vec3& yaw_axis_I,
                              const Vec3& gyro_bias_I, double b_eff, const YawRateAlignmentOptions& options) {
  ImuSample first_imu;
  WheelSample first_wheel;
  if (!imu(first_imu) || !wheels(first_wheel)) throw std::invalid_argument("alignYawRates: an empty stream");
  YawRateGrids g;
  g.t_ref_ns = first_imu.t_ns;
  g.dt_s = 1.0 / options.grid_hz;
  const auto seconds = [&](TimeNs t_ns) { return toSeconds(t_ns - g.t_ref_ns); };
  g.t0_s = std::max(seconds(first_imu.t_ns), seconds(first_wheel.t_ns));
  LinearResampler gyro(g.t0_s, g.dt_s, options.max_gap_s), wheel(g.t0_s, g.dt_s, options.max_gap_s);
  double t1_imu = 0.0, t1_wheel = 0.0;
  ImuSample s = first_imu;
  do {
    t1_imu = seconds(s.t_ns);
    gyro.add(t1_imu, yaw_axis_I.dot(s.w_m - gyro_bias_I));
  } while (imu(s));
  WheelSample w = first_wheel;
  do {
    t1_wheel = seconds(w.t_ns);
    wheel.add(t1_wheel, (w.v_right - w.v_left) / b_eff);
  } while (wheels(w));
  const double t1 = std::min(t1_imu, t1_wheel);
  if (t1 - g.t0_s < 4.0 * options.max_lag_s) {
    throw std::invalid_argument("imu0 and wheel0 overlap for less than " + std::to_string(4.0 * options.max_lag_s) +
                                " s: too short to align their yaw rates");
  }
  const auto count = static_cast<std::size_t>((t1 - g.t0_s) * options.grid_hz) + 1;
  g.gyro = gyro.take(count);
  g.wheel = wheel.take(count);
  return g;
}

int windowSamples(double window_s, const YawRateAlignmentOptions& options) {
  return static_cast<int>(std::lround(window_s * options.grid_hz));
}

/// Everything but the gain, from the grids; the moving averages one at a time.
YawRateAlignment matchYawRates(const YawRateGrids& g, const YawRateAlignmentOptions& options) {
  const int max_lag = static_cast<int>(std::lround(options.max_lag_s * options.grid_hz));
  YawRateAlignment result;
  {
    std::vector<double> both_gyro, both_wheel;
    for (std::size_t i = 0; i < g.gyro.size(); ++i) {
      if (!std::isfinite(g.gyro[i]) || !std::isfinite(g.wheel[i])) continue;
      both_gyro.push_back(g.gyro[i]);
      both_wheel.push_back(g.wheel[i]);
    }
    result.grid_samples = both_gyro.size();
    result.gyro_yaw_rate_std = stdOf(both_gyro);
    result.wheel_yaw_rate_std = stdOf(both_wheel);
  }
  result.raw = bestMatch(g.gyro, g.wheel, max_lag, g.dt_s);
  for (double window_s : options.smoothing_windows_s) {
    YawRateMatch match =
        bestMatch(centredMovingAverage(g.gyro, windowSamples(window_s, options)), g.wheel, max_lag, g.dt_s);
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
  return result;
}

}  // namespace

YawRateAlignment alignYawRates(const std::vector<ImuSample>& imu, const std::vector<WheelSample>& wheels,
                               const Vec3& yaw_axis_I, const Vec3& gyro_bias_I, double b_eff,
                               const YawRateAlignmentOptions& options) {
  const YawRateGrids g = resampleYawRates(sourceOf(imu), sourceOf(wheels), yaw_axis_I, gyro_bias_I, b_eff, options);
  YawRateAlignment result = matchYawRates(g, options);

  // The gain at the (sub-sample) lag: the wheels resampled at grid + lag, so
  // the two line up without rounding the lag to the grid.
  const YawRateMatch& fit = result.smoothing ? *result.smoothing : result.raw;
  std::vector<double> t_wheel_shifted, wheel_yaw;
  for (const WheelSample& s : wheels) {
    t_wheel_shifted.push_back(toSeconds(s.t_ns - g.t_ref_ns) - fit.lag_s);
    wheel_yaw.push_back((s.v_right - s.v_left) / b_eff);
  }
  const std::vector<double> wheel_aligned =
      resampleLinear(t_wheel_shifted, wheel_yaw, g.t0_s, g.dt_s, g.gyro.size(), options.max_gap_s).values;
  const std::vector<double> reference =
      result.smoothing ? centredMovingAverage(g.gyro, windowSamples(result.smoothing->smoothing_s, options)) : g.gyro;
  result.gain = gainAtLag(reference, wheel_aligned, 0);
  return result;
}

YawRateAlignment alignYawRates(SampleSource<ImuSample> imu, SampleSource<WheelSample> wheels, const Vec3& yaw_axis_I,
                               const Vec3& gyro_bias_I, double b_eff, const YawRateAlignmentOptions& options) {
  return matchYawRates(
      resampleYawRates(std::move(imu), std::move(wheels), yaw_axis_I, gyro_bias_I, b_eff, options), options);
}

}  // namespace skidvio
