#pragma once
/// Smoothed wheel odometry (docs/simulator.md "Drawn robots"): many robot
/// controllers report track speeds that are a moving average of the encoder
/// speeds, so the wheel stream lags the motion by about half the window. The
/// simulator models this as a causal moving average of the true track speeds,
///
///   o_smoothed(t) = (1 / W) * integral over [t - W, t] of o(s) ds,
///
/// with o(s) linear between the pushed samples (the simulator pushes one per
/// integration step, <= 1 ms) and equal to the first sample before it. A step
/// in o becomes a ramp of length W.
#include <deque>

#include "core/types.h"

namespace skidvio::sim {

class CausalMovingAverage {
 public:
  /// window_s > 0: the averaging window W, s.
  explicit CausalMovingAverage(double window_s);

  /// Appends the signal's value at t_ns (strictly after the previous sample).
  void push(TimeNs t_ns, const Vec2& value);
  /// The average over [t - W, t], t the last pushed time; zero before any push.
  Vec2 average() const;
  double windowSeconds() const { return toSeconds(window_ns_); }

 private:
  struct Knot {
    TimeNs t_ns;
    Vec2 value;
    Vec2 integral;  ///< integral of the signal from the first knot to t_ns
  };
  /// Integral of the signal from the first knot to t_ns (t_ns within or before the knots).
  Vec2 integralAt(TimeNs t_ns) const;

  TimeNs window_ns_;
  std::deque<Knot> knots_;  ///< the last knots, covering at least [t - W, t]
};

}  // namespace skidvio::sim
