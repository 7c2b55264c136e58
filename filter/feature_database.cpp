#include "filter/feature_database.h"

#include <algorithm>

namespace skidvio {

void FeatureDatabase::add(std::int64_t id, TimeNs t_ns, const Vec2& xy) {
  FeatureTrack& track = tracks_[id];
  track.id = id;
  if (!track.clone_times.empty() && track.clone_times.back() == t_ns) {
    track.xy.back() = xy;  // a second observation in the same frame replaces the first
    return;
  }
  track.clone_times.push_back(t_ns);
  track.xy.push_back(xy);
}

std::vector<FeatureTrack> FeatureDatabase::takeLost(TimeNs t_latest) {
  std::vector<FeatureTrack> lost;
  for (auto it = tracks_.begin(); it != tracks_.end();) {
    if (it->second.clone_times.back() != t_latest) {
      lost.push_back(std::move(it->second));
      it = tracks_.erase(it);
    } else {
      ++it;
    }
  }
  return lost;
}

std::vector<FeatureTrack> FeatureDatabase::takeObservedAt(TimeNs t_oldest) {
  std::vector<FeatureTrack> spanning;
  for (auto it = tracks_.begin(); it != tracks_.end();) {
    const auto& times = it->second.clone_times;
    if (std::find(times.begin(), times.end(), t_oldest) != times.end()) {
      spanning.push_back(std::move(it->second));
      it = tracks_.erase(it);
    } else {
      ++it;
    }
  }
  return spanning;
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
    it = track.clone_times.empty() ? tracks_.erase(it) : std::next(it);
  }
}

}  // namespace skidvio
