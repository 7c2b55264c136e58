#include "tools/doctor/still_periods.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/sample_window.h"
#include "tools/doctor/sample_statistics.h"

namespace skidvio {
namespace {

/// rms of |a_m - mean a_m| over the samples.
double accelSpread(const std::vector<ImuSample>& imu) {
  if (imu.size() < 2) return std::numeric_limits<double>::quiet_NaN();
  Vec3 mean = Vec3::Zero();
  for (const ImuSample& s : imu) mean += s.a_m;
  mean /= static_cast<double>(imu.size());
  double sum_sq = 0.0;
  for (const ImuSample& s : imu) sum_sq += (s.a_m - mean).squaredNorm();
  return std::sqrt(sum_sq / static_cast<double>(imu.size()));
}

struct WindowTest {
  TimeNs begin_ns = 0;
  bool wheels_still = false;
  bool filter_still = false;
  double accel_spread = 0.0;
};

}  // namespace

std::vector<StillPeriod> findStillPeriods(const std::vector<ImuSample>& imu, const std::vector<WheelSample>& wheels,
                                          const StillPeriodOptions& options) {
  std::vector<StillPeriod> periods;
  if (imu.empty() || wheels.empty()) return periods;
  const TimeNs begin_ns = std::max(imu.front().t_ns, wheels.front().t_ns);
  const TimeNs end_ns = std::min(imu.back().t_ns, wheels.back().t_ns);
  const TimeNs window_ns = fromSeconds(options.window_s);
  const TimeNs step_ns = std::max<TimeNs>(1, fromSeconds(options.step_s));
  const TimeNs trim_ns = fromSeconds(options.trim_s);
  // The wheel part of the filter's test alone: its IMU thresholds lifted.
  StillDetectorOptions wheels_only = options.detector;
  wheels_only.max_gyro_norm = std::numeric_limits<double>::infinity();
  wheels_only.max_accel_std = std::numeric_limits<double>::infinity();

  std::vector<WindowTest> tests;
  std::vector<double> moving_spread;
  for (TimeNs t = begin_ns; t + window_ns <= end_ns; t += step_ns) {
    const std::vector<ImuSample> imu_window = samplesBetween(imu, t, t + window_ns);
    const std::vector<WheelSample> wheel_window = samplesBetween(wheels, t, t + window_ns);
    WindowTest test;
    test.begin_ns = t;
    test.wheels_still = detectStill(imu_window, wheel_window, wheels_only).still;
    test.filter_still = test.wheels_still && detectStill(imu_window, wheel_window, options.detector).still;
    test.accel_spread = accelSpread(imu_window);
    if (!test.wheels_still && std::isfinite(test.accel_spread)) moving_spread.push_back(test.accel_spread);
    tests.push_back(test);
  }
  const double quiet_spread =
      moving_spread.empty() ? 0.0 : options.quiet_accel_ratio * medianOf(moving_spread);

  struct Run {
    TimeNs begin_ns, end_ns;
    int windows, filter_still;
  };
  std::vector<Run> runs;
  for (const WindowTest& test : tests) {
    const bool still = test.filter_still || (test.wheels_still && test.accel_spread < quiet_spread);
    if (!still) continue;
    if (!runs.empty() && test.begin_ns <= runs.back().end_ns) {
      runs.back().end_ns = test.begin_ns + window_ns;
    } else {
      runs.push_back({test.begin_ns, test.begin_ns + window_ns, 0, 0});
    }
    ++runs.back().windows;
    runs.back().filter_still += test.filter_still ? 1 : 0;
  }
  for (const Run& run : runs) {
    StillPeriod p;
    p.begin_ns = run.begin_ns + trim_ns;
    p.end_ns = run.end_ns - trim_ns;
    p.filter_still_share = static_cast<double>(run.filter_still) / run.windows;
    if (p.durationS() >= options.min_duration_s) periods.push_back(p);
  }
  return periods;
}

bool inStillPeriod(const std::vector<StillPeriod>& periods, TimeNs t_ns) {
  return std::any_of(periods.begin(), periods.end(), [&](const StillPeriod& p) { return p.contains(t_ns); });
}

}  // namespace skidvio
