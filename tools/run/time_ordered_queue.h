#pragma once
/// The merge of the three sensor streams into one time-ordered sequence,
/// shared by the offline run and the ROS node (docs/ros.md "Message order").
///
/// Every sample is first put on the IMU's clock (wheels.time_offset_s,
/// camera.time_offset_s), then kept sorted by (stamp, stream): at equal
/// stamps IMU before wheels before camera (SensorStream). The offline run
/// keeps one look-ahead sample per stream in it and always takes the
/// earliest (popEarliest): the streams are sorted files. The node pushes
/// messages as they arrive and takes a sample only once a sample stamped
/// `window_ns` later has arrived (popReady): messages that arrive out of
/// order, or late by less than the window, are sorted back, so the
/// sequence is the one the offline run processes.
///
/// Faults degrade: a repeated stamp of a stream keeps the first sample; a
/// sample older than its stream's last released one is dropped; one that
/// sorts before an already released sample of another stream (late beyond
/// the window) is released next, out of order, and counted. The queue is
/// bounded: beyond max_samples (or max_frames camera frames) the earliest is
/// released early, counted. Memory is thus fixed whatever the run length.
#include <array>
#include <cstddef>
#include <map>
#include <optional>
#include <utility>

#include "tools/run/sensor_sample.h"

namespace skidvio {

struct TimeOrderedQueueOptions {
  TimeNs wheel_offset_ns = 0;   ///< added to wheel stamps (wheels.time_offset_s)
  TimeNs camera_offset_ns = 0;  ///< added to camera stamps (camera.time_offset_s)
  /// popReady releases a sample once the newest stamp is at least this much
  /// later (data time, ns; >= 0).
  TimeNs window_ns = 0;
  std::size_t max_samples = 20000;  ///< of all streams together (>= 1)
  std::size_t max_frames = 30;      ///< camera frames (they may hold images; >= 1)
};

/// What happened to the samples of one stream.
struct QueueStreamCounters {
  long received = 0;
  long duplicates = 0;      ///< dropped: the stamp of a queued or released sample of the stream
  long dropped_late = 0;    ///< dropped: older than the stream's last released sample
  long late = 0;            ///< released out of order: it came after a later sample of another stream was released
  long released_early = 0;  ///< released before the window passed, because the queue was full
};

enum class PushOutcome { kQueued, kDuplicate, kDroppedLate };

class TimeOrderedQueue {
 public:
  /// std::invalid_argument for a negative window or a zero bound.
  explicit TimeOrderedQueue(const TimeOrderedQueueOptions& options);

  /// Adds a sample (its stamp shifted onto the IMU's clock).
  PushOutcome push(SensorSample sample);

  /// The earliest sample, if its stamp is at least window_ns before the
  /// newest one, or if the queue is over its bounds.
  std::optional<SensorSample> popReady();
  /// The earliest sample, whatever the window (end of data, an idle flush).
  std::optional<SensorSample> popEarliest();

  bool empty() const { return queue_.empty(); }
  std::size_t size() const { return queue_.size(); }
  std::size_t queued(SensorStream stream) const { return queued_[index(stream)]; }
  /// Newest stamp pushed (IMU clock); nullopt before the first.
  std::optional<TimeNs> newestNs() const { return newest_ns_; }
  /// Latest stamp released (a late sample released after it does not lower
  /// it); nullopt before the first.
  std::optional<TimeNs> lastReleasedNs() const { return last_released_; }
  const QueueStreamCounters& counters(SensorStream stream) const { return counters_[index(stream)]; }
  std::size_t maxDepth() const { return max_depth_; }
  const TimeOrderedQueueOptions& options() const { return options_; }

  /// Visits the queued samples in release order (e.g. the IMU samples the
  /// node predicts through before they are released).
  template <class F>
  void forEachQueued(F f) const {
    for (const auto& [key, sample] : queue_) f(sample);
  }

 private:
  using Key = std::pair<TimeNs, int>;  ///< (stamp, stream)
  static int index(SensorStream s) { return static_cast<int>(s); }
  bool overBounds() const;
  SensorSample release();

  TimeOrderedQueueOptions options_;
  std::map<Key, SensorSample> queue_;
  std::array<std::size_t, kNumSensorStreams> queued_{};
  std::array<std::optional<TimeNs>, kNumSensorStreams> last_released_of_{};
  std::array<QueueStreamCounters, kNumSensorStreams> counters_{};
  std::optional<TimeNs> newest_ns_;
  std::optional<TimeNs> last_released_;
  std::optional<Key> last_released_key_;
  std::size_t max_depth_ = 0;
};

}  // namespace skidvio
