#include "tools/sim/landmark_world.h"

#include <algorithm>
#include <cmath>

namespace skidvio::sim {

LandmarkWorld::LandmarkWorld(const WorldOptions& o, const Terrain& terrain, const std::vector<Vec3>& path_G,
                             std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * unit(rng); };
  // Scattered points around centre, denser near it.
  auto scatter = [&](const Vec2& centre, double count) {
    while (count > 0.0) {
      if (count < 1.0 && unit(rng) > count) break;
      count -= 1.0;
      const double u = unit(rng);
      const double d = o.min_distance_m + (o.max_distance_m - o.min_distance_m) * u * u;
      const double bearing = uniform(0.0, 2.0 * M_PI);
      const double x = centre.x() + d * std::cos(bearing), y = centre.y() + d * std::sin(bearing);
      const double ground = terrain.height(x, y);
      const double up = unit(rng) < o.ground_fraction ? 0.0 : uniform(0.2, o.max_height_m);
      add(Vec3(x, y, ground + up), up == 0.0 ? terrain.normal(x, y) : Vec3::Zero());
    }
  };
  // Where the path starts and ends the robot looks beyond it: more points there.
  if (!path_G.empty()) {
    scatter(path_G.front().head<2>(), 20.0 * o.landmarks_per_m);
    scatter(path_G.back().head<2>(), 20.0 * o.landmarks_per_m);
  }
  // Walk the path in 1 m steps.
  double carry = 0.0, since_wall = 0.0, since_object = 0.0;
  for (std::size_t i = 1; i < path_G.size(); ++i) {
    const Vec2 a = path_G[i - 1].head<2>(), b = path_G[i].head<2>();
    const double seg = (b - a).norm();
    carry += seg;
    since_wall += seg;
    since_object += seg;
    const Vec2 heading = seg > 1e-9 ? Vec2((b - a) / seg) : Vec2(1.0, 0.0);
    while (carry >= 1.0) {
      carry -= 1.0;
      scatter(b, o.landmarks_per_m);
    }
    const Vec2 left(-heading.y(), heading.x());
    if (since_wall >= o.wall_spacing_m) {
      since_wall = 0.0;
      const double side = unit(rng) < 0.5 ? -1.0 : 1.0;
      // Named steps: the order of two draws in one expression is unspecified
      // (simulator.cpp, gauss3); this is the order g++ took on x86-64.
      const double ahead = uniform(-5.0, 15.0), across = uniform(5.0, 15.0);
      const Vec2 centre = b + side * across * left + ahead * heading;
      const double angle = std::atan2(heading.y(), heading.x()) + uniform(-0.5, 0.5);
      const Vec2 along(std::cos(angle), std::sin(angle));
      const double length = uniform(6.0, 15.0), height = uniform(2.0, 4.0);
      const double base = terrain.height(centre.x(), centre.y());
      walls_.push_back({centre, along, length, height, base});
      const Vec3 normal(-along.y(), along.x(), 0.0);
      for (int k = 0; k < o.wall_points; ++k) {
        const Vec2 q = centre + uniform(-0.5, 0.5) * length * along;
        add(Vec3(q.x(), q.y(), base + uniform(0.1, height)), normal);
      }
    }
    if (since_object >= o.object_spacing_m) {
      since_object = 0.0;
      const double side = unit(rng) < 0.5 ? -1.0 : 1.0;
      const double ahead = uniform(0.0, 10.0), across = uniform(2.5, 10.0);
      const Vec2 centre = b + side * across * left + ahead * heading;
      const double half = uniform(0.4, 1.0), height = uniform(0.5, 2.0);
      const double base = terrain.height(centre.x(), centre.y());
      boxes_.push_back({centre, half, height, base});
      for (int k = 0; k < o.object_points; ++k) {
        // A point on one of the four vertical faces or the top.
        const int face = static_cast<int>(unit(rng) * 5.0);
        double fx = uniform(-half, half), fy = uniform(-half, half), fz = uniform(0.0, height);
        if (face == 0) fx = half;
        if (face == 1) fx = -half;
        if (face == 2) fy = half;
        if (face == 3) fy = -half;
        if (face >= 4) fz = height;
        const Vec3 normal = face == 0 ? Vec3::UnitX()
                            : face == 1 ? Vec3(-Vec3::UnitX())
                            : face == 2 ? Vec3::UnitY()
                            : face == 3 ? Vec3(-Vec3::UnitY())
                                        : Vec3::UnitZ();
        add(Vec3(centre.x() + fx, centre.y() + fy, base + fz), normal);
      }
    }
  }
}

void LandmarkWorld::add(const Vec3& p, const Vec3& normal_G) {
  const int cx = static_cast<int>(std::floor(p.x() / cell_m_));
  const int cy = static_cast<int>(std::floor(p.y() / cell_m_));
  grid_[cellKey(cx, cy)].push_back(static_cast<int>(points_.size()));
  points_.push_back(p);
  normals_.push_back(normal_G);
}

std::vector<int> LandmarkWorld::near(const Vec3& p_G, double radius_m) const {
  std::vector<int> out;
  const int r = static_cast<int>(std::ceil(radius_m / cell_m_));
  const int cx = static_cast<int>(std::floor(p_G.x() / cell_m_));
  const int cy = static_cast<int>(std::floor(p_G.y() / cell_m_));
  const double r2 = radius_m * radius_m;
  for (int i = cx - r; i <= cx + r; ++i) {
    for (int j = cy - r; j <= cy + r; ++j) {
      const auto it = grid_.find(cellKey(i, j));
      if (it == grid_.end()) continue;
      for (int idx : it->second)
        if ((points_[idx] - p_G).squaredNorm() <= r2) out.push_back(idx);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace skidvio::sim
