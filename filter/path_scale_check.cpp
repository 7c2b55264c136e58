#include "filter/path_scale_check.h"

#include <algorithm>
#include <cmath>
#include <iterator>

namespace skidvio {

double rawWheelDistance(const std::vector<WheelSample>& wheels, TimeNs t0_ns, TimeNs t1_ns) {
  // From the last sample at or before t0 (it holds into the interval) to the
  // last one before t1.
  auto it = std::upper_bound(wheels.begin(), wheels.end(), t0_ns,
                             [](TimeNs t, const WheelSample& s) { return t < s.t_ns; });
  if (it != wheels.begin()) --it;
  double d = 0.0;
  for (; it != wheels.end() && std::next(it) != wheels.end() && it->t_ns < t1_ns; ++it) {
    const TimeNs a = std::max(it->t_ns, t0_ns), b = std::min(std::next(it)->t_ns, t1_ns);
    if (b > a) d += 0.5 * std::abs(it->v_left + it->v_right) * toSeconds(b - a);
  }
  return d;
}

bool PathScaleCheck::add(double estimate_step_m, double raw_wheel_distance_m) {
  estimate_m_ += estimate_step_m;
  wheels_m_ += raw_wheel_distance_m;
  if (wheels_m_ < options_.window_m) return false;
  last_ratio_ = estimate_m_ / wheels_m_;
  estimate_m_ = wheels_m_ = 0.0;
  return last_ratio_ > options_.max_ratio || last_ratio_ < 1.0 / options_.max_ratio;
}

}  // namespace skidvio
