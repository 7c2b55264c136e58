#include "tools/run/time_ordered_queue.h"

#include <algorithm>
#include <stdexcept>

namespace skidvio {

const char* sensorStreamName(SensorStream stream) {
  switch (stream) {
    case SensorStream::kImu: return "imu0";
    case SensorStream::kWheels: return "wheel0";
    case SensorStream::kCamera: return "cam0";
  }
  return "?";
}

TimeOrderedQueue::TimeOrderedQueue(const TimeOrderedQueueOptions& options) : options_(options) {
  if (options_.window_ns < 0) throw std::invalid_argument("TimeOrderedQueue: the window must not be negative");
  if (options_.max_samples < 1 || options_.max_frames < 1)
    throw std::invalid_argument("TimeOrderedQueue: the bounds must be at least 1");
}

PushOutcome TimeOrderedQueue::push(SensorSample sample) {
  const SensorStream stream = streamOf(sample);
  const int s = index(stream);
  QueueStreamCounters& c = counters_[s];
  ++c.received;
  if (stream == SensorStream::kWheels) setStamp(sample, stampOf(sample) + options_.wheel_offset_ns);
  if (stream == SensorStream::kCamera) setStamp(sample, stampOf(sample) + options_.camera_offset_ns);
  const TimeNs t = stampOf(sample);
  const std::optional<TimeNs>& last = last_released_of_[s];
  if (last && t < *last) {
    ++c.dropped_late;
    return PushOutcome::kDroppedLate;
  }
  const Key key{t, s};
  if ((last && t == *last) || queue_.count(key) > 0) {
    ++c.duplicates;
    return PushOutcome::kDuplicate;
  }
  if (last_released_key_ && key < *last_released_key_) ++c.late;
  queue_.emplace(key, std::move(sample));
  ++queued_[s];
  newest_ns_ = newest_ns_ ? std::max(*newest_ns_, t) : t;
  max_depth_ = std::max(max_depth_, queue_.size());
  return PushOutcome::kQueued;
}

bool TimeOrderedQueue::overBounds() const {
  return queue_.size() > options_.max_samples || queued_[index(SensorStream::kCamera)] > options_.max_frames;
}

std::optional<SensorSample> TimeOrderedQueue::popReady() {
  if (queue_.empty()) return std::nullopt;
  const TimeNs t = queue_.begin()->first.first;
  if (t <= *newest_ns_ - options_.window_ns) return release();
  if (!overBounds()) return std::nullopt;
  ++counters_[queue_.begin()->first.second].released_early;
  return release();
}

std::optional<SensorSample> TimeOrderedQueue::popEarliest() {
  if (queue_.empty()) return std::nullopt;
  return release();
}

SensorSample TimeOrderedQueue::release() {
  auto it = queue_.begin();
  const Key key = it->first;
  SensorSample sample = std::move(it->second);
  queue_.erase(it);
  --queued_[key.second];
  last_released_of_[key.second] = key.first;
  // A late sample sorts before the last released one: the order stays that of the latest.
  if (!last_released_key_ || *last_released_key_ < key) last_released_key_ = key;
  last_released_ = last_released_key_->first;
  return sample;
}

}  // namespace skidvio
