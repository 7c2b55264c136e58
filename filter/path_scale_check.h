#pragma once
/// The estimate's planar path against the raw wheels' (the mean track speed
/// integrated, no xi). A track speed scale alpha is a physical factor near
/// 1, so over a stretch of driving the two paths agree within a small factor
/// whatever xi is; a ratio far outside that is an estimate that has lost its
/// scale together with its alphas, which every check through the current xi
/// misses (the wheels' speed through a collapsed alpha agrees with the
/// collapsed estimate: docs/health.md "A path the wheels cannot explain").

#include <vector>

#include "core/sensor_data.h"

namespace skidvio {

/// The distance the mean track speed |v_left + v_right| / 2 drives over
/// [t0_ns, t1_ns], each sample held until the next (m): the robot's path if
/// both alphas were 1, whatever X_v and Y are.
double rawWheelDistance(const std::vector<WheelSample>& wheels, TimeNs t0_ns, TimeNs t1_ns);

struct PathScaleCheckOptions {
  double window_m = 10.0;  ///< raw wheel distance of one comparison, m
  double max_ratio = 3.0;  ///< the paths' ratio may be in [1 / max_ratio, max_ratio]
};

class PathScaleCheck {
 public:
  explicit PathScaleCheck(const PathScaleCheckOptions& options = {}) : options_(options) {}

  /// One keyframe interval: the estimate's planar step and the raw wheels'
  /// distance (both >= 0, m). True when this completes a window whose ratio
  /// is outside the band (then lastRatio() gives it); the window restarts.
  bool add(double estimate_step_m, double raw_wheel_distance_m);
  double lastRatio() const { return last_ratio_; }

 private:
  PathScaleCheckOptions options_;
  double estimate_m_ = 0.0, wheels_m_ = 0.0, last_ratio_ = 1.0;
};

}  // namespace skidvio
