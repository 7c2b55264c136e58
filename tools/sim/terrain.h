#pragma once
/// The simulated ground: a smooth height field z = h(x, y) in G, a sum of
/// Gaussian bumps and tanh ramps drawn from a fixed seed, multiplied by flat
/// masks (a flat floor always surrounds the start, so the robot starts level
/// at the origin of G). The amplitude is scaled so that the steepest slope
/// over the scenario's area equals max_slope_deg (docs/simulator.md).
#include <cmath>
#include <random>
#include <vector>

#include "core/types.h"
#include "tools/sim/taylor_jet.h"

namespace skidvio::sim {

/// A disk where the ground is flat (height 0), blending smoothly to the
/// rolling terrain over blend_m outside its radius.
struct FlatFloor {
  double x = 0.0, y = 0.0;  ///< centre in G, m
  double radius_m = 5.0;
  double blend_m = 5.0;
};

struct TerrainOptions {
  bool enabled = true;            ///< false: flat ground everywhere
  double max_slope_deg = 5.0;     ///< steepest slope over the area, degrees
  int bump_count = 30;            ///< Gaussian hills and hollows
  int ramp_count = 3;             ///< long tanh ramps
  double min_feature_m = 6.0;     ///< smallest bump sigma / ramp width, m
  double max_feature_m = 20.0;    ///< largest bump sigma / ramp width, m
  Vec2 center = Vec2::Zero();     ///< centre of the area in G, m (set by the scenario)
  double half_extent_m = 60.0;    ///< half side of the square area, m (set by the scenario)
  double start_flat_radius_m = 2.0;  ///< flat floor around the start
  double start_flat_blend_m = 3.0;
  std::vector<FlatFloor> flat_floors;  ///< more flat floors
};

class Terrain {
 public:
  /// Draws the bumps and ramps from rng (the terrain's own generator).
  Terrain(const TerrainOptions& options, std::mt19937_64& rng);

  /// Height h and gradient (h_x, h_y) at (x, y) in G (m, dimensionless).
  /// Works for double and Jet scalars.
  template <class T>
  void heightAndGradient(const T& x, const T& y, T& h, T& h_x, T& h_y) const;

  double height(double x, double y) const;
  Vec2 gradient(double x, double y) const;
  /// Upward unit normal in G.
  Vec3 normal(double x, double y) const;
  /// Slope angle at (x, y), rad.
  double slope(double x, double y) const;

  /// The steepest slope found on the area grid after scaling, rad.
  double maxSlopeOnGrid() const { return max_slope_rad_; }

 private:
  struct Bump {
    double x, y, amplitude, inv_two_sigma2;
  };
  struct Ramp {
    double dx, dy, offset, height, inv_width;
  };
  struct Mask {
    double x, y, r2_in, inv_span;  // smootherstep of (r^2 - r_in^2) * inv_span
  };
  template <class T>
  void raw(const T& x, const T& y, T& h, T& h_x, T& h_y) const;

  bool enabled_;
  double scale_ = 1.0;
  double max_slope_rad_ = 0.0;
  std::vector<Bump> bumps_;
  std::vector<Ramp> ramps_;
  std::vector<Mask> masks_;
};

// ---- template implementation ----

template <class T>
void Terrain::raw(const T& x, const T& y, T& h, T& h_x, T& h_y) const {
  using std::exp;
  h = T(0.0);
  h_x = T(0.0);
  h_y = T(0.0);
  for (const Bump& b : bumps_) {
    const T dx = x - b.x;
    const T dy = y - b.y;
    const double q = (valueOf(dx) * valueOf(dx) + valueOf(dy) * valueOf(dy)) * b.inv_two_sigma2;
    if (q > 40.0) continue;  // exp(-40) ~ 4e-18: exactly negligible
    const T e = exp(-(dx * dx + dy * dy) * b.inv_two_sigma2) * b.amplitude;
    h += e;
    h_x -= e * dx * (2.0 * b.inv_two_sigma2);
    h_y -= e * dy * (2.0 * b.inv_two_sigma2);
  }
  for (const Ramp& r : ramps_) {
    // height * (1 + tanh(z)) / 2 with z = (d . p - offset) / width.
    const T z = ((x * r.dx + y * r.dy) - r.offset) * r.inv_width;
    if (std::abs(valueOf(z)) > 20.0) {
      if (valueOf(z) > 0) h += r.height;
      continue;
    }
    const T e = exp(z * 2.0);
    const T th = 1.0 - 2.0 / (e + 1.0);
    h += (th + 1.0) * (0.5 * r.height);
    const T dh_dz = (1.0 - th * th) * (0.5 * r.height * r.inv_width);
    h_x += dh_dz * r.dx;
    h_y += dh_dz * r.dy;
  }
}

template <class T>
void Terrain::heightAndGradient(const T& x, const T& y, T& h, T& h_x, T& h_y) const {
  if (!enabled_) {
    h = T(0.0);
    h_x = T(0.0);
    h_y = T(0.0);
    return;
  }
  raw(x, y, h, h_x, h_y);
  h = h * scale_;
  h_x = h_x * scale_;
  h_y = h_y * scale_;
  for (const Mask& m : masks_) {
    const T dx = x - m.x;
    const T dy = y - m.y;
    const T u = (dx * dx + dy * dy - m.r2_in) * m.inv_span;
    const double uv = valueOf(u);
    if (uv >= 1.0) continue;
    if (uv <= 0.0) {
      h = T(0.0);
      h_x = T(0.0);
      h_y = T(0.0);
      return;
    }
    // w = smoothstep7(u) (C3), dw/du = 140 u^3 (1 - u)^3.
    const T w = smoothstep7(u);
    const T q = u * (1.0 - u);
    const T dw_du = q * q * q * 140.0;
    const T dw_dx = dw_du * dx * (2.0 * m.inv_span);
    const T dw_dy = dw_du * dy * (2.0 * m.inv_span);
    h_x = h_x * w + h * dw_dx;
    h_y = h_y * w + h * dw_dy;
    h = h * w;
  }
}

}  // namespace skidvio::sim
