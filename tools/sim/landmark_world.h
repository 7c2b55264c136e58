#pragma once
/// The simulated world the camera sees: 3-D landmarks in G on the ground, on
/// walls and on box-shaped objects, scattered 1-40 m around the path the
/// robot actually drove, with a grid index for visibility queries. It also
/// keeps the surfaces the points lie on (walls, boxes, the ground normal at
/// each point) so that the image renderer (image_renderer.h) can draw them.
#include <cstdint>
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

/// A vertical wall: the rectangle {centre + s * along, z} for |s| <= length/2
/// and base_z - kBuriedDepthM <= z <= base_z + height_m (G, m). Its landmarks
/// lie on it (z from base_z + 0.1 m up).
struct Wall {
  Vec2 centre = Vec2::Zero();
  Vec2 along = Vec2::UnitX();  ///< unit, horizontal
  double length_m = 0.0;
  double height_m = 0.0;
  double base_z = 0.0;  ///< terrain height at the centre
};

/// A box with faces along the G axes: |x - centre.x|, |y - centre.y| <=
/// half_m, base_z - kBuriedDepthM <= z <= base_z + height_m (G, m).
struct Box {
  Vec2 centre = Vec2::Zero();
  double half_m = 0.0;
  double height_m = 0.0;
  double base_z = 0.0;  ///< terrain height at the centre
};

/// How far walls and boxes reach below base_z, so that they meet sloping
/// ground without a gap, m.
constexpr double kBuriedDepthM = 2.0;

class LandmarkWorld {
 public:
  /// Landmarks around the polyline path_G (robot positions, any spacing).
  LandmarkWorld(const WorldOptions& options, const Terrain& terrain, const std::vector<Vec3>& path_G,
                std::mt19937_64& rng);

  const std::vector<Vec3>& landmarks() const { return points_; }
  /// Unit normal (G) of the surface each landmark lies on (the ground, a wall
  /// or a box face), aligned with landmarks(); zero for a point in the air.
  const std::vector<Vec3>& surfaceNormals() const { return normals_; }
  const std::vector<Wall>& walls() const { return walls_; }
  const std::vector<Box>& boxes() const { return boxes_; }
  /// Indices of the landmarks within radius_m of p_G (in index order).
  std::vector<int> near(const Vec3& p_G, double radius_m) const;

 private:
  /// cx in the high, cy in the low 32 bits; shifted as unsigned, since a
  /// negative signed left shift is undefined before C++20 (UBSan found it).
  static std::int64_t cellKey(int cx, int cy) {
    return static_cast<std::int64_t>((std::uint64_t{static_cast<std::uint32_t>(cx)} << 32) |
                                     std::uint64_t{static_cast<std::uint32_t>(cy)});
  }
  void add(const Vec3& p, const Vec3& normal_G);

  double cell_m_ = 10.0;
  std::vector<Vec3> points_;
  std::vector<Vec3> normals_;
  std::vector<Wall> walls_;
  std::vector<Box> boxes_;
  std::unordered_map<std::int64_t, std::vector<int>> grid_;
};

}  // namespace skidvio::sim
