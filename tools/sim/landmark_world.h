#pragma once
/// The simulated world the camera sees: 3-D landmarks in G on the ground, on
/// walls and on box-shaped objects, scattered 1-40 m around the path the
/// robot actually drove, with a grid index for visibility queries.
#include <random>
#include <unordered_map>
#include <vector>

#include "core/types.h"
#include "tools/sim/terrain.h"

namespace skidvio::sim {

struct WorldOptions {
  double landmarks_per_m = 15.0;     ///< scattered points per metre of path
  double min_distance_m = 1.0;      ///< from the path, m
  double max_distance_m = 40.0;     ///< from the path, m
  double ground_fraction = 0.4;     ///< share of scattered points on the ground
  double max_height_m = 4.0;        ///< scattered points above the ground up to this, m
  double wall_spacing_m = 20.0;     ///< one wall per this much path, m
  int wall_points = 80;
  double object_spacing_m = 10.0;   ///< one box per this much path, m
  int object_points = 30;
};

class LandmarkWorld {
 public:
  /// Landmarks around the polyline path_G (robot positions, any spacing).
  LandmarkWorld(const WorldOptions& options, const Terrain& terrain, const std::vector<Vec3>& path_G,
                std::mt19937_64& rng);

  const std::vector<Vec3>& landmarks() const { return points_; }
  /// Indices of the landmarks within radius_m of p_G (in index order).
  std::vector<int> near(const Vec3& p_G, double radius_m) const;

 private:
  static std::int64_t cellKey(int cx, int cy) { return (static_cast<std::int64_t>(cx) << 32) ^ (cy & 0xffffffffLL); }
  void add(const Vec3& p);

  double cell_m_ = 10.0;
  std::vector<Vec3> points_;
  std::unordered_map<std::int64_t, std::vector<int>> grid_;
};

}  // namespace skidvio::sim
