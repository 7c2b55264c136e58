#include "tools/sim/terrain_map.h"

#include <limits>
#include <utility>

namespace skidvio::sim {

const EnumNames<TerrainType>& terrainTypeNames() {
  static const EnumNames<TerrainType> names = {
      {"lawn", TerrainType::kLawn},
      {"cement_brick", TerrainType::kCementBrick},
      {"wooden_bridge", TerrainType::kWoodenBridge},
      {"muddy_road", TerrainType::kMuddyRoad},
      {"asphalt", TerrainType::kAsphalt},
      {"ceramic_tiles", TerrainType::kCeramicTiles},
      {"carpet", TerrainType::kCarpet},
      {"wooden_floor", TerrainType::kWoodenFloor},
  };
  return names;
}

std::string terrainTypeName(TerrainType type) {
  for (const auto& entry : terrainTypeNames())
    if (entry.second == type) return entry.first;
  return "unknown";
}

Xi nominalXi(TerrainType type, double alpha_scale) {
  Xi xi;
  switch (type) {
    case TerrainType::kLawn: xi << 0.030, 0.340, -0.320, 0.880, 0.900; break;
    case TerrainType::kCementBrick: xi << 0.010, 0.290, -0.310, 0.950, 0.930; break;
    case TerrainType::kWoodenBridge: xi << -0.020, 0.270, -0.260, 0.970, 0.960; break;
    case TerrainType::kMuddyRoad: xi << 0.040, 0.350, -0.330, 0.850, 0.870; break;
    case TerrainType::kAsphalt: xi << 0.015, 0.310, -0.300, 0.960, 0.970; break;
    case TerrainType::kCeramicTiles: xi << -0.010, 0.260, -0.280, 0.980, 0.990; break;
    case TerrainType::kCarpet: xi << 0.020, 0.330, -0.340, 0.920, 0.900; break;
    case TerrainType::kWoodenFloor: xi << -0.015, 0.250, -0.270, 0.990, 0.970; break;
  }
  xi(XiIndex::alpha_l) *= alpha_scale;
  xi(XiIndex::alpha_r) *= alpha_scale;
  return xi;
}

TerrainMap::TerrainMap(std::vector<TerrainSeed> seeds, TerrainType default_type)
    : seeds_(std::move(seeds)), default_type_(default_type) {}

TerrainType TerrainMap::typeAt(double x, double y) const {
  TerrainType best = default_type_;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (const TerrainSeed& s : seeds_) {
    const double d2 = (s.x - x) * (s.x - x) + (s.y - y) * (s.y - y);
    if (d2 < best_d2) {
      best_d2 = d2;
      best = s.type;
    }
  }
  return best;
}

}  // namespace skidvio::sim
