#include "filter/path_scale_check.h"

#include <algorithm>
#include <cmath>

namespace skidvio {

double rawWheelDistance(const std::vector<WheelSample>& wheels, TimeNs t0_ns, TimeNs t1_ns) {
  double d = 0.0;
  for (std::size_t i = 0; i + 1 < wheels.size(); ++i) {
    const TimeNs a = std::max(wheels[i].t_ns, t0_ns), b = std::min(wheels[i + 1].t_ns, t1_ns);
    if (b > a) d += 0.5 * std::abs(wheels[i].v_left + wheels[i].v_right) * toSeconds(b - a);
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
