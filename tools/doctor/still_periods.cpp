#include "tools/doctor/still_periods.h"

#include <algorithm>

namespace skidvio {
namespace {

/// The samples of `stream` with begin_ns <= t_ns <= end_ns.
template <typename Sample>
std::vector<Sample> window(const std::vector<Sample>& stream, TimeNs begin_ns, TimeNs end_ns) {
  const auto by_time = [](const Sample& s, TimeNs t) { return s.t_ns < t; };
  const auto first = std::lower_bound(stream.begin(), stream.end(), begin_ns, by_time);
  auto last = first;
  while (last != stream.end() && last->t_ns <= end_ns) ++last;
  return std::vector<Sample>(first, last);
}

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

  std::vector<StillPeriod> merged;
  for (TimeNs t = begin_ns; t + window_ns <= end_ns; t += step_ns) {
    if (!detectStill(window(imu, t, t + window_ns), window(wheels, t, t + window_ns), options.detector).still) {
      continue;
    }
    if (!merged.empty() && t <= merged.back().end_ns) {
      merged.back().end_ns = t + window_ns;
    } else {
      merged.push_back({t, t + window_ns});
    }
  }
  for (StillPeriod p : merged) {
    p.begin_ns += trim_ns;
    p.end_ns -= trim_ns;
    if (p.durationS() >= options.min_duration_s) periods.push_back(p);
  }
  return periods;
}

bool inStillPeriod(const std::vector<StillPeriod>& periods, TimeNs t_ns) {
  return std::any_of(periods.begin(), periods.end(), [&](const StillPeriod& p) { return p.contains(t_ns); });
}

}  // namespace skidvio
