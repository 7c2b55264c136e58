#pragma once
/// Planar paths for the driver to follow: a polyline in the x-y plane of G
/// with its cumulative arc length, a generator of smooth closed loops that
/// start and end at the origin heading +x, and the conversion of a recorded
/// trajectory's x-y into a path that starts there.
#include <random>
#include <vector>

#include "core/types.h"

namespace skidvio::sim {

struct Path {
  std::vector<Vec2> points;  ///< G, m, about 0.25 m apart
  std::vector<double> s;     ///< arc length at each point, m
  bool closed = false;       ///< ends where it starts
  double length() const { return s.empty() ? 0.0 : s.back(); }
  /// Point at arc length (clamped to [0, length]).
  Vec2 at(double arc) const;
};

/// Polyline through the points, resampled at spacing_m.
Path makePath(const std::vector<Vec2>& points, double spacing_m, bool closed);

/// A smooth closed loop of about length_m (within 1%): a perturbed ellipse
/// with lateral wiggles of about wiggle_m, traversed counter-clockwise,
/// starting and ending at the origin of G heading along +x.
Path makeLoopPath(double length_m, double wiggle_m, std::mt19937_64& rng);

/// The x-y of a recorded trajectory moved so that it starts at the origin
/// heading +x (the direction from the first point to the first point at least
/// 1 m away). Closed when it ends within 2 m of its start. Throws
/// std::invalid_argument when the points span less than 2 m.
Path pathFromTrajectory(const std::vector<Vec2>& xy);

}  // namespace skidvio::sim
