#include "tools/sim/true_xi.h"

#include <cmath>
#include <limits>

namespace skidvio::sim {

TrueXi::TrueXi(const XiProcessOptions& xo, const SlipOptions& so, TerrainType initial, std::uint64_t seed)
    : xo_(xo), so_(so), rng_(seed) {
  const Xi x0 = nominalXi(initial);
  transitions_.push_back({-std::numeric_limits<double>::infinity(), x0, x0, initial});
  control_.assign(3, Xi::Zero());  // knots -1, 0, 1: the walk starts at zero, at rest
  std::exponential_distribution<double> gap(1.0 / so_.mean_interval_s);
  next_slip_t_ = gap(rng_);
}

void TrueXi::setTerrain(TerrainType type, double t) {
  const Transition& last = transitions_.back();
  if (last.type == type) return;
  const double start = std::max(t, last.t_start + xo_.transition_s);
  const Xi from = last.to;  // blends never overlap, so the previous one has ended
  transitions_.push_back({start, from, nominalXi(type), type});
}

void TrueXi::extendTo(double t) {
  std::normal_distribution<double> n01(0.0, 1.0);
  const double h = xo_.random_walk_knot_s;
  const double rho = std::exp(-h / xo_.random_walk_time_constant_s);
  const double kick = std::sqrt(1.0 - rho * rho);
  while (static_cast<double>(control_.size()) - 4.0 < t / h + 1.0) {
    Xi next;
    for (int i = 0; i < 5; ++i) next(i) = rho * control_.back()(i) + kick * xo_.random_walk_sigma(i) * n01(rng_);
    control_.push_back(next);
  }
  if (!so_.enabled) return;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::exponential_distribution<double> gap(1.0 / so_.mean_interval_s);
  while (next_slip_t_ < t + so_.max_duration_s) {
    SlipEvent e;
    e.t_start = next_slip_t_;
    e.duration = so_.min_duration_s + (so_.max_duration_s - so_.min_duration_s) * unit(rng_);
    e.lateral = (2.0 * unit(rng_) - 1.0) * so_.max_lateral_mps;
    e.yaw = (2.0 * unit(rng_) - 1.0) * so_.max_yaw_radps;
    slips_.push_back(e);
    next_slip_t_ = e.t_start + e.duration + gap(rng_);
  }
}

Xi TrueXi::xiValue(double t) const {
  const Xi5<double> a = xi(t);
  Xi out;
  for (int i = 0; i < 5; ++i) out(i) = a[i];
  return out;
}

const TrueXi::SlipEvent* TrueXi::slipAt(double t) const {
  if (!so_.enabled) return nullptr;
  for (auto it = slips_.rbegin(); it != slips_.rend(); ++it) {
    if (it->t_start <= t) return t < it->t_start + it->duration ? &*it : nullptr;
  }
  return nullptr;
}

bool TrueXi::slipActive(double t) const { return slipAt(t) != nullptr; }

TerrainType TrueXi::terrainAt(double t) const {
  for (auto it = transitions_.rbegin(); it != transitions_.rend(); ++it)
    if (it->t_start <= t) return it->type;
  return transitions_.front().type;
}

}  // namespace skidvio::sim
