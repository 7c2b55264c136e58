#pragma once
/// Terrain types and where they are: the eight surfaces of the paper's
/// experiments, each with the true ICR parameters xi a Jackal has on it, and a
/// map from a position in G to the terrain type there (nearest of a set of
/// seeds: Voronoi regions). docs/simulator.md lists the values.
#include <string>
#include <vector>

#include "core/config_reader.h"
#include "core/icr_model.h"
#include "core/types.h"

namespace skidvio::sim {

enum class TerrainType {
  kLawn,
  kCementBrick,
  kWoodenBridge,
  kMuddyRoad,
  kAsphalt,
  kCeramicTiles,
  kCarpet,
  kWoodenFloor,
};
constexpr int kTerrainTypeCount = 8;

/// Names as in the paper (lawn, cement_brick, ...), for configs and files.
const EnumNames<TerrainType>& terrainTypeNames();
std::string terrainTypeName(TerrainType type);

/// The nominal true xi [X_v, Y_l, Y_r, alpha_l, alpha_r] (m, m, m, -, -) on a
/// terrain: asymmetric, |X_v| < 0.05 m, Y_l ~ -Y_r in 0.25-0.35 m, alpha in
/// 0.85-1.0. alpha_scale multiplies both alphas: a drawn robot's tracks
/// transmit less of their speed than the paper's Jackal (drawn_robot.h).
Xi nominalXi(TerrainType type, double alpha_scale = 1.0);

/// One region seed: every point nearer to (x, y) than to any other seed has
/// this terrain type.
struct TerrainSeed {
  double x = 0.0, y = 0.0;  ///< G, m
  TerrainType type = TerrainType::kAsphalt;
};

class TerrainMap {
 public:
  /// With no seeds the whole world is default_type.
  TerrainMap(std::vector<TerrainSeed> seeds, TerrainType default_type);
  TerrainType typeAt(double x, double y) const;
  const std::vector<TerrainSeed>& seeds() const { return seeds_; }

 private:
  std::vector<TerrainSeed> seeds_;
  TerrainType default_type_;
};

}  // namespace skidvio::sim
