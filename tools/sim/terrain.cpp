#include "tools/sim/terrain.h"

#include <algorithm>

namespace skidvio::sim {

Terrain::Terrain(const TerrainOptions& o, std::mt19937_64& rng) : enabled_(o.enabled) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * unit(rng); };
  const double ext = o.half_extent_m + o.max_feature_m;
  for (int i = 0; i < o.bump_count; ++i) {
    const double sigma = uniform(o.min_feature_m, o.max_feature_m);
    Bump b;
    b.x = o.center.x() + uniform(-ext, ext);
    b.y = o.center.y() + uniform(-ext, ext);
    b.amplitude = uniform(-1.0, 1.0) * sigma;  // slope of each ~ amplitude / sigma
    b.inv_two_sigma2 = 1.0 / (2.0 * sigma * sigma);
    bumps_.push_back(b);
  }
  for (int i = 0; i < o.ramp_count; ++i) {
    const double dir = uniform(0.0, 2.0 * M_PI);
    Ramp r;
    r.dx = std::cos(dir);
    r.dy = std::sin(dir);
    const double width = uniform(o.min_feature_m, o.max_feature_m);
    r.offset = r.dx * o.center.x() + r.dy * o.center.y() + uniform(-o.half_extent_m, o.half_extent_m);
    r.height = uniform(0.5, 1.5) * width;
    r.inv_width = 1.0 / width;
    ramps_.push_back(r);
  }
  auto addMask = [&](double x, double y, double radius, double blend) {
    Mask m;
    m.x = x;
    m.y = y;
    m.r2_in = radius * radius;
    const double r_out = radius + std::max(blend, 1e-3);
    m.inv_span = 1.0 / (r_out * r_out - m.r2_in);
    masks_.push_back(m);
  };
  addMask(0.0, 0.0, o.start_flat_radius_m, o.start_flat_blend_m);
  for (const FlatFloor& f : o.flat_floors) addMask(f.x, f.y, f.radius_m, f.blend_m);

  if (!enabled_) return;
  // Scale so the steepest slope on a grid over the area is max_slope_deg.
  const double step = std::max(0.5, o.min_feature_m / 6.0);
  const int n = static_cast<int>(std::ceil(2.0 * o.half_extent_m / step));
  double max_grad = 0.0;
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j) {
      const double x = o.center.x() - o.half_extent_m + i * step;
      const double y = o.center.y() - o.half_extent_m + j * step;
      double h, hx, hy;
      heightAndGradient(x, y, h, hx, hy);
      max_grad = std::max(max_grad, std::hypot(hx, hy));
    }
  }
  if (max_grad > 0.0 && o.max_slope_deg > 0.0) {
    scale_ = std::tan(o.max_slope_deg * M_PI / 180.0) / max_grad;
  } else {
    scale_ = 0.0;
  }
  max_slope_rad_ = std::atan(max_grad * scale_);
}

double Terrain::height(double x, double y) const {
  double h, hx, hy;
  heightAndGradient(x, y, h, hx, hy);
  return h;
}

Vec2 Terrain::gradient(double x, double y) const {
  double h, hx, hy;
  heightAndGradient(x, y, h, hx, hy);
  return Vec2(hx, hy);
}

Vec3 Terrain::normal(double x, double y) const {
  const Vec2 g = gradient(x, y);
  return Vec3(-g.x(), -g.y(), 1.0).normalized();
}

double Terrain::slope(double x, double y) const { return std::atan(gradient(x, y).norm()); }

}  // namespace skidvio::sim
