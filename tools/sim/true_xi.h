#pragma once
/// The true ICR parameters over time (docs/simulator.md "True xi"):
///
///   xi(t) = blend of the nominal xi of the terrain types crossed (each change
///           of terrain blends over transition_s with a C3 smoothstep)
///         + a slow random walk (a uniform cubic B-spline whose control points
///           follow an Ornstein-Uhlenbeck process, starting at zero),
///           with both alphas then times alpha_scale (a drawn robot)
///
/// and short slip events, smooth bumps of extra lateral velocity and yaw rate
/// in O that the ICR model does not explain. Everything is at least C2 in time and is
/// evaluated on double or Jet scalars, so the IMU stays exact.
#include <array>
#include <random>
#include <vector>

#include "core/icr_model.h"
#include "tools/sim/taylor_jet.h"
#include "tools/sim/terrain_map.h"

namespace skidvio::sim {

struct XiProcessOptions {
  double transition_s = 0.5;         ///< blend time when the terrain type changes, s
  bool random_walk = true;           ///< slow random walk of xi within a terrain
  double random_walk_knot_s = 2.0;   ///< B-spline knot spacing, s
  double random_walk_time_constant_s = 30.0;  ///< OU correlation time, s
  Vec5 random_walk_sigma = (Vec5() << 0.004, 0.008, 0.008, 0.008, 0.008).finished();  ///< stationary std (m, m, m, -, -)
  /// Multiplies the true alphas (the terrain's nominal ones with their random
  /// walk): 1 for the paper's robot, 0.8-1.0 for a drawn one (drawn_robot.h),
  /// whose tracks then transmit that share of the paper's robot's speed on
  /// every terrain at every instant.
  double alpha_scale = 1.0;
};

struct SlipOptions {
  bool enabled = true;
  double mean_interval_s = 25.0;   ///< mean time between slip events (exponential), s
  double min_duration_s = 0.5;
  double max_duration_s = 1.5;
  double max_lateral_mps = 0.08;   ///< peak extra v_y, m/s (sign random)
  double max_yaw_radps = 0.12;     ///< peak extra w_z, rad/s (sign random)
  double reference_speed_mps = 0.5;  ///< slip scales with m/(1+m), m = (o_l^2+o_r^2)/(2 v_ref^2)
};

template <class T>
using Xi5 = std::array<T, 5>;

class TrueXi {
 public:
  TrueXi(const XiProcessOptions& xi_options, const SlipOptions& slip_options, TerrainType initial,
         std::uint64_t seed);

  /// Tells the process the terrain under the robot at time t (s since start);
  /// a change schedules a blend starting at t (or when the previous blend ends).
  void setTerrain(TerrainType type, double t);
  /// Draws random-walk control points and slip events up to time t (s). Call
  /// before evaluating at times up to t.
  void extendTo(double t);

  /// True xi at time t (s), without slip.
  template <class T>
  Xi5<T> xi(const T& t) const;
  Xi xiValue(double t) const;

  /// Extra body velocity of a slip event at time t: dv_y (m/s), dw_z (rad/s),
  /// scaled by the wheel speeds so a robot at rest does not slip.
  template <class T>
  void slip(const T& t, const T& o_l, const T& o_r, T& dv_y, T& dw_z) const;
  /// True when a slip event is active at t.
  bool slipActive(double t) const;

  /// Terrain type the current (latest) blend goes to.
  TerrainType terrainAt(double t) const;
  int slipEventCount() const { return static_cast<int>(slips_.size()); }

 private:
  struct Transition {
    double t_start;
    Xi from, to;
    TerrainType type;
  };
  struct SlipEvent {
    double t_start, duration, lateral, yaw;
  };
  const SlipEvent* slipAt(double t) const;

  XiProcessOptions xo_;
  SlipOptions so_;
  std::mt19937_64 rng_;
  std::vector<Transition> transitions_;
  std::vector<Xi> control_;  ///< control_[i] is the B-spline point of knot i - 1
  std::vector<SlipEvent> slips_;
  double next_slip_t_ = 0.0;
};

// ---- templates ----

template <class T>
Xi5<T> TrueXi::xi(const T& t) const {
  const double tv = valueOf(t);
  // Last transition that started at or before t (transitions_[0] starts at -inf).
  std::size_t k = transitions_.size() - 1;
  while (k > 0 && transitions_[k].t_start > tv) --k;
  const Transition& tr = transitions_[k];
  Xi5<T> out;
  T s = T(1.0);
  if (k > 0) s = smoothstep7((t - tr.t_start) * (1.0 / xo_.transition_s));
  for (int i = 0; i < 5; ++i) out[i] = s * (tr.to(i) - tr.from(i)) + tr.from(i);
  if (xo_.random_walk) {
    const double h = xo_.random_walk_knot_s;
    int j = static_cast<int>(std::floor(tv / h));
    // Before the first extendTo() (the samples at t = 0) only the three zero
    // points of the start exist: the missing ones are zero too, never read
    // past the vector (that read gave NaNs once the heap held other data).
    const int size = static_cast<int>(control_.size());
    if (j + 3 >= size) j = size - 4;
    if (j < 0) j = 0;
    const T u = t * (1.0 / h) - static_cast<double>(j);
    const T u2 = u * u, u3 = u2 * u;
    const T om = 1.0 - u;
    const T b0 = om * om * om * (1.0 / 6.0);
    const T b1 = (u3 * 3.0 - u2 * 6.0 + 4.0) * (1.0 / 6.0);
    const T b2 = (u3 * -3.0 + u2 * 3.0 + u * 3.0 + 1.0) * (1.0 / 6.0);
    const T b3 = u3 * (1.0 / 6.0);
    auto point = [&](int index) { return index < size ? control_[index] : Xi::Zero().eval(); };
    const Xi c0 = point(j), c1 = point(j + 1), c2 = point(j + 2), c3 = point(j + 3);
    for (int i = 0; i < 5; ++i) out[i] += b0 * c0(i) + b1 * c1(i) + b2 * c2(i) + b3 * c3(i);
  }
  out[XiIndex::alpha_l] = out[XiIndex::alpha_l] * xo_.alpha_scale;  // x 1.0 is exact: the fixed robot is unchanged
  out[XiIndex::alpha_r] = out[XiIndex::alpha_r] * xo_.alpha_scale;
  return out;
}

template <class T>
void TrueXi::slip(const T& t, const T& o_l, const T& o_r, T& dv_y, T& dw_z) const {
  dv_y = T(0.0);
  dw_z = T(0.0);
  const SlipEvent* e = slipAt(valueOf(t));
  if (!e) return;
  const T tau = (t - e->t_start) * (1.0 / e->duration);
  const T q = tau * (1.0 - tau);
  const T q2 = q * q;
  const T bump = q2 * q2 * 256.0;  // peak 1 at the middle, C3 at both ends
  const T m = (o_l * o_l + o_r * o_r) * (0.5 / (so_.reference_speed_mps * so_.reference_speed_mps));
  const T g = bump * m / (m + 1.0);
  dv_y = g * e->lateral;
  dw_z = g * e->yaw;
}

}  // namespace skidvio::sim
