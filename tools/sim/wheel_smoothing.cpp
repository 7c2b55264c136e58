#include "tools/sim/wheel_smoothing.h"

#include <cassert>

namespace skidvio::sim {

CausalMovingAverage::CausalMovingAverage(double window_s) : window_ns_(fromSeconds(window_s)) {
  assert(window_ns_ > 0 && "a moving average needs a positive window");
}

void CausalMovingAverage::push(TimeNs t_ns, const Vec2& value) {
  Knot k{t_ns, value, Vec2::Zero()};
  if (!knots_.empty()) {
    const Knot& last = knots_.back();
    assert(t_ns > last.t_ns && "moving-average samples must be in increasing time");
    k.integral = last.integral + 0.5 * toSeconds(t_ns - last.t_ns) * (last.value + value);  // trapezoid: exact
  }
  knots_.push_back(k);
  // Keep one knot at or before t - W, so integralAt(t - W) interpolates.
  const TimeNs start = t_ns - window_ns_;
  while (knots_.size() > 2 && knots_[1].t_ns <= start) knots_.pop_front();
}

Vec2 CausalMovingAverage::integralAt(TimeNs t_ns) const {
  const Knot& first = knots_.front();
  if (t_ns <= first.t_ns) return first.integral - toSeconds(first.t_ns - t_ns) * first.value;  // constant before
  std::size_t i = 1;  // t_ns is near the front: the window's start
  while (i + 1 < knots_.size() && knots_[i].t_ns < t_ns) ++i;
  const Knot& a = knots_[i - 1];
  const Knot& b = knots_[i];
  // The signal is linear on [a, b]: its integral from a is quadratic in s = t - t_a.
  const double s = toSeconds(t_ns - a.t_ns), h = toSeconds(b.t_ns - a.t_ns);
  return a.integral + s * a.value + (0.5 * s * s / h) * (b.value - a.value);
}

Vec2 CausalMovingAverage::average() const {
  if (knots_.empty()) return Vec2::Zero();
  const Knot& last = knots_.back();
  return (last.integral - integralAt(last.t_ns - window_ns_)) / toSeconds(window_ns_);
}

}  // namespace skidvio::sim
