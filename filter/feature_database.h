#pragma once
/// The feature observations of the current clone window, by feature id: what
/// the MSCKF update consumes (DESIGN.md section 8). Only keyframes add
/// observations. A track leaves the database when it is used (lost, or
/// spanning the window) or when all its observations are marginalized, so
/// its size is bounded by the window, not by the run.
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "core/types.h"

namespace skidvio {

/// One feature's observations: clone times and undistorted normalized
/// coordinates, oldest first.
struct FeatureTrack {
  std::int64_t id = 0;
  std::vector<TimeNs> clone_times;
  std::vector<Vec2> xy;
};

class FeatureDatabase {
 public:
  /// Adds the observation of feature `id` at clone time t_ns (times must not
  /// decrease for one feature).
  void add(std::int64_t id, TimeNs t_ns, const Vec2& xy);

  /// Removes and returns the tracks that were not observed at t_latest (lost).
  std::vector<FeatureTrack> takeLost(TimeNs t_latest);

  /// Removes and returns the tracks with an observation at t_oldest: the clone
  /// about to be marginalized, so these tracks span the window.
  std::vector<FeatureTrack> takeObservedAt(TimeNs t_oldest);

  /// Drops every observation at t_ns (a marginalized clone); tracks left empty go.
  void removeCloneTime(TimeNs t_ns);

  std::size_t size() const { return tracks_.size(); }

 private:
  std::unordered_map<std::int64_t, FeatureTrack> tracks_;
};

}  // namespace skidvio
