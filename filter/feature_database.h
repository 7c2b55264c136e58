#pragma once
/// The feature observations of the current clone window, by feature id: what
/// the MSCKF update consumes (DESIGN.md section 8). Only keyframes add
/// observations. A track leaves the database when it is used (lost, or
/// spanning the window) or when all its observations are marginalized, so
/// its size is bounded by the window, not by the run.
///
/// No heap allocation once warm (issue 21): the hash map's nodes of the
/// tracks that leave are kept, with their vectors' capacity, and reused for
/// new feature ids; taken tracks stay alive (and their pointers valid) until
/// recycleTaken().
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
  /// max_track_length: observations a track can reach (the clone window);
  /// each new track's vectors reserve it, so that they never grow later.
  explicit FeatureDatabase(std::size_t max_track_length = 0) : max_track_length_(max_track_length) {
    // The node lists grow to the most tracks taken or spare at once (a few
    // hundred); reserved so that a new high does not allocate mid-run.
    taken_.reserve(kReservedNodes);
    spare_.reserve(kReservedNodes);
  }

  /// Adds the observation of feature `id` at clone time t_ns (times must not
  /// decrease for one feature).
  void add(std::int64_t id, TimeNs t_ns, const Vec2& xy);

  /// Moves the tracks that were not observed at t_latest (lost) out of the
  /// database and appends pointers to them to `out`; they stay valid until
  /// recycleTaken().
  void takeLost(TimeNs t_latest, std::vector<const FeatureTrack*>* out);

  /// As takeLost, for the tracks with an observation at t_oldest: the clone
  /// about to be marginalized, so these tracks span the window.
  void takeObservedAt(TimeNs t_oldest, std::vector<const FeatureTrack*>* out);

  /// Ends the life of the taken tracks (their pointers dangle from here): their
  /// storage is kept for new feature ids.
  void recycleTaken();

  /// Drops every observation at t_ns (a marginalized clone); tracks left empty go.
  void removeCloneTime(TimeNs t_ns);

  /// Forgets every track (a filter reset), keeping the storage.
  void clear();

  std::size_t size() const { return tracks_.size(); }

 private:
  using Map = std::unordered_map<std::int64_t, FeatureTrack>;
  /// Removes *it from the map into `into`; returns the next iterator.
  Map::iterator extract(Map::iterator it, std::vector<Map::node_type>* into);
  /// Moves the tracks `take` holds for into taken_, their pointers into `out`.
  template <class Predicate>
  void takeIf(const Predicate& take, std::vector<const FeatureTrack*>* out);

  std::size_t max_track_length_;
  Map tracks_;
  static constexpr std::size_t kReservedNodes = 1024;
  std::vector<Map::node_type> taken_;  ///< handed out by take*, until recycleTaken
  std::vector<Map::node_type> spare_;  ///< emptied nodes, for new ids
};

}  // namespace skidvio
