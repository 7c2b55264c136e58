#include "filter/feature_database.h"

#include <algorithm>
#include <utility>

namespace skidvio {

void FeatureDatabase::add(std::int64_t id, TimeNs t_ns, const Vec2& xy) {
  auto it = tracks_.find(id);
  if (it == tracks_.end()) {
    if (spare_.empty()) {
      FeatureTrack fresh;
      fresh.clone_times.reserve(max_track_length_);
      fresh.xy.reserve(max_track_length_);
      it = tracks_.emplace(id, std::move(fresh)).first;
    } else {
      // A node of a track that left: its vectors keep their capacity.
      Map::node_type node = std::move(spare_.back());
      spare_.pop_back();
      node.key() = id;
      it = tracks_.insert(std::move(node)).position;
    }
  }
  FeatureTrack& track = it->second;
  track.id = id;
  if (!track.clone_times.empty() && track.clone_times.back() == t_ns) {
    track.xy.back() = xy;  // a second observation in the same frame replaces the first
    return;
  }
  track.clone_times.push_back(t_ns);
  track.xy.push_back(xy);
}

FeatureDatabase::Map::iterator FeatureDatabase::extract(Map::iterator it, std::vector<Map::node_type>* into) {
  const auto next = std::next(it);
  into->push_back(tracks_.extract(it));
  return next;
}

template <class Predicate>
void FeatureDatabase::takeIf(const Predicate& take, std::vector<const FeatureTrack*>* out) {
  for (auto it = tracks_.begin(); it != tracks_.end();) {
    if (take(it->second)) {
      it = extract(it, &taken_);
      out->push_back(&taken_.back().mapped());  // the node does not move with its handle
    } else {
      ++it;
    }
  }
}

void FeatureDatabase::takeLost(TimeNs t_latest, std::vector<const FeatureTrack*>* out) {
  takeIf([&](const FeatureTrack& track) { return track.clone_times.back() != t_latest; }, out);
}

void FeatureDatabase::takeObservedAt(TimeNs t_oldest, std::vector<const FeatureTrack*>* out) {
  takeIf(
      [&](const FeatureTrack& track) {
        return std::find(track.clone_times.begin(), track.clone_times.end(), t_oldest) != track.clone_times.end();
      },
      out);
}

void FeatureDatabase::recycleTaken() {
  for (Map::node_type& node : taken_) {
    node.mapped().clone_times.clear();
    node.mapped().xy.clear();
    spare_.push_back(std::move(node));
  }
  taken_.clear();
}

void FeatureDatabase::removeCloneTime(TimeNs t_ns) {
  for (auto it = tracks_.begin(); it != tracks_.end();) {
    FeatureTrack& track = it->second;
    for (std::size_t i = 0; i < track.clone_times.size();) {
      if (track.clone_times[i] == t_ns) {
        track.clone_times.erase(track.clone_times.begin() + static_cast<long>(i));
        track.xy.erase(track.xy.begin() + static_cast<long>(i));
      } else {
        ++i;
      }
    }
    it = track.clone_times.empty() ? extract(it, &spare_) : std::next(it);
  }
}

void FeatureDatabase::clear() {
  recycleTaken();
  for (auto it = tracks_.begin(); it != tracks_.end();) it = extract(it, &taken_);
  recycleTaken();
}

}  // namespace skidvio
