#pragma once
/// The commanded left/right track speeds: a uniform quintic B-spline in time
/// (C4, so the body acceleration is smooth enough for a 200 Hz IMU to be
/// integrated to 4th order) whose control points the driver appends as it
/// goes. Knot j is at t = j * knot_period_s; the spline on [t_j, t_j+1] uses
/// control points P_{j-2} .. P_{j+3}; the point appended at knot j is P_{j+3}.
#include <cmath>
#include <vector>

#include "core/types.h"
#include "tools/sim/taylor_jet.h"

namespace skidvio::sim {

class WheelCommand {
 public:
  /// Starts at rest: P_{-2} .. P_2 = 0.
  explicit WheelCommand(double knot_period_s) : period_(knot_period_s), points_(kOrder - 1, Vec2::Zero()) {}

  double knotPeriod() const { return period_; }
  /// Appends the next control point [o_l, o_r] (m/s).
  void push(const Vec2& o) { points_.push_back(o); }
  const Vec2& lastPoint() const { return points_.back(); }
  /// Number of knots whose segment is fully defined.
  int definedSegments() const { return static_cast<int>(points_.size()) - (kOrder - 1); }

  /// Track speeds at time t (s since start), double or Jet.
  template <class T>
  void eval(const T& t, T& o_l, T& o_r) const {
    const double tv = valueOf(t);
    int j = static_cast<int>(std::floor(tv / period_));
    if (j < 0) j = 0;
    if (j + kOrder > static_cast<int>(points_.size())) j = static_cast<int>(points_.size()) - kOrder;
    if (j < 0) {  // nothing pushed yet: at rest
      o_l = T(0.0);
      o_r = T(0.0);
      return;
    }
    const T u = t * (1.0 / period_) - static_cast<double>(j);
    const T u2 = u * u, u3 = u2 * u, u4 = u3 * u, u5 = u4 * u;
    const T om = 1.0 - u;
    const T om2 = om * om;
    const double k = 1.0 / 120.0;
    const T b[kOrder] = {om2 * om2 * om * k,
                         (u5 * 5.0 - u4 * 20.0 + u3 * 20.0 + u2 * 20.0 - u * 50.0 + 26.0) * k,
                         (u5 * -10.0 + u4 * 30.0 - u2 * 60.0 + 66.0) * k,
                         (u5 * 10.0 - u4 * 20.0 - u3 * 20.0 + u2 * 20.0 + u * 50.0 + 26.0) * k,
                         (u5 * -5.0 + u4 * 5.0 + u3 * 10.0 + u2 * 10.0 + u * 5.0 + 1.0) * k,
                         u5 * k};
    o_l = T(0.0);
    o_r = T(0.0);
    for (int i = 0; i < kOrder; ++i) {
      o_l += b[i] * points_[j + i].x();
      o_r += b[i] * points_[j + i].y();
    }
  }

 private:
  static constexpr int kOrder = 6;  ///< control points per segment (degree 5)
  double period_;
  std::vector<Vec2> points_;
};

}  // namespace skidvio::sim
