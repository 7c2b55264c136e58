#include <catch2/catch.hpp>

#include <algorithm>
#include <random>
#include <stdexcept>
#include <vector>

#include "tools/run/time_ordered_queue.h"

using namespace skidvio;

namespace {

ImuSample imu(TimeNs t) {
  ImuSample s;
  s.t_ns = t;
  return s;
}
WheelSample wheel(TimeNs t) { return WheelSample{t, 0.0, 0.0}; }
CameraSample frame(TimeNs t) {
  CameraSample s;
  s.t_ns = t;
  s.tracks = FeatureFrame{t, {}};
  return s;
}

struct Released {
  TimeNs t;
  SensorStream stream;
  bool operator==(const Released& o) const { return t == o.t && stream == o.stream; }
};

std::vector<Released> drainReady(TimeOrderedQueue& q) {
  std::vector<Released> out;
  while (std::optional<SensorSample> s = q.popReady()) out.push_back({stampOf(*s), streamOf(*s)});
  return out;
}
std::vector<Released> drainAll(TimeOrderedQueue& q) {
  std::vector<Released> out;
  while (std::optional<SensorSample> s = q.popEarliest()) out.push_back({stampOf(*s), streamOf(*s)});
  return out;
}

}  // namespace

TEST_CASE("TimeOrderedQueue: equal stamps go IMU, wheels, camera whatever the arrival", "[tools][queue]") {
  TimeOrderedQueue q({});
  q.push(frame(100));
  q.push(wheel(100));
  q.push(imu(100));
  q.push(imu(50));
  const std::vector<Released> out = drainAll(q);
  const std::vector<Released> expected = {
      {50, SensorStream::kImu}, {100, SensorStream::kImu}, {100, SensorStream::kWheels}, {100, SensorStream::kCamera}};
  CHECK(out == expected);
}

TEST_CASE("TimeOrderedQueue: the window holds a sample until a later one has arrived", "[tools][queue]") {
  TimeOrderedQueueOptions o;
  o.window_ns = 10;
  TimeOrderedQueue q(o);
  q.push(imu(100));
  CHECK(drainReady(q).empty());
  q.push(wheel(109));
  CHECK(drainReady(q).empty());  // 100 > 109 - 10
  q.push(imu(110));
  const std::vector<Released> first = {{100, SensorStream::kImu}};
  CHECK(drainReady(q) == first);
  CHECK(q.size() == 2);
  CHECK(q.lastReleasedNs() == TimeNs(100));
  CHECK(q.newestNs() == TimeNs(110));
}

TEST_CASE("TimeOrderedQueue: arrivals shuffled within the window come out as the sorted merge", "[tools][queue]") {
  // Streams at 200, 100 and 10 Hz; each message arrives up to 40 ms after
  // its stamp (jitter), so arrival order differs from stamp order both
  // within and across streams. With a 50 ms window the released sequence is
  // the sorted one the offline run processes.
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<TimeNs> jitter(0, 40'000'000);
  struct Arrival {
    TimeNs arrival;
    SensorSample sample;
  };
  std::vector<Arrival> arrivals;
  std::vector<Released> sorted;
  for (TimeNs t = 0; t < 2'000'000'000; t += 5'000'000) {
    arrivals.push_back({t + jitter(rng), imu(t)});
    sorted.push_back({t, SensorStream::kImu});
    if (t % 10'000'000 == 0) {
      arrivals.push_back({t + jitter(rng), wheel(t)});
      sorted.push_back({t, SensorStream::kWheels});
    }
    if (t % 100'000'000 == 0) {
      arrivals.push_back({t + jitter(rng), frame(t)});
      sorted.push_back({t, SensorStream::kCamera});
    }
  }
  std::stable_sort(arrivals.begin(), arrivals.end(),
                   [](const Arrival& a, const Arrival& b) { return a.arrival < b.arrival; });
  std::stable_sort(sorted.begin(), sorted.end(), [](const Released& a, const Released& b) {
    return a.t < b.t || (a.t == b.t && a.stream < b.stream);
  });
  TimeOrderedQueueOptions o;
  o.window_ns = 50'000'000;
  TimeOrderedQueue q(o);
  std::vector<Released> out;
  for (const Arrival& a : arrivals) {
    REQUIRE(q.push(a.sample) == PushOutcome::kQueued);
    const std::vector<Released> ready = drainReady(q);
    out.insert(out.end(), ready.begin(), ready.end());
  }
  const std::vector<Released> rest = drainAll(q);
  out.insert(out.end(), rest.begin(), rest.end());
  CHECK(out == sorted);
  for (SensorStream s : {SensorStream::kImu, SensorStream::kWheels, SensorStream::kCamera}) {
    CHECK(q.counters(s).late == 0);
    CHECK(q.counters(s).dropped_late == 0);
    CHECK(q.counters(s).released_early == 0);
  }
  // Bounded by the window: at 310 samples per second, 50 ms plus 40 ms of jitter hold ~30.
  CHECK(q.maxDepth() < 60);

  // The same arrivals with a window shorter than the jitter: some samples are
  // late, and each is counted, released or dropped, never lost silently.
  o.window_ns = 5'000'000;
  TimeOrderedQueue short_window(o);
  long pushed = 0, released = 0, dropped = 0;
  for (const Arrival& a : arrivals) {
    if (short_window.push(a.sample) != PushOutcome::kQueued) ++dropped;
    ++pushed;
    released += static_cast<long>(drainReady(short_window).size());
  }
  released += static_cast<long>(drainAll(short_window).size());
  long late = 0, dropped_late = 0;
  for (SensorStream s : {SensorStream::kImu, SensorStream::kWheels, SensorStream::kCamera}) {
    late += short_window.counters(s).late;
    dropped_late += short_window.counters(s).dropped_late;
  }
  CHECK(late > 0);
  CHECK(dropped_late == dropped);
  CHECK(released + dropped == pushed);
}

TEST_CASE("TimeOrderedQueue: repeated, stale and late samples", "[tools][queue]") {
  TimeOrderedQueue q({});
  CHECK(q.push(imu(10)) == PushOutcome::kQueued);
  CHECK(q.push(imu(10)) == PushOutcome::kDuplicate);  // queued stamp: the first stays
  CHECK(q.push(wheel(10)) == PushOutcome::kQueued);   // another stream may share it
  CHECK(q.push(imu(20)) == PushOutcome::kQueued);
  CHECK(drainReady(q).size() == 3);  // window 0: everything up to the newest stamp
  CHECK(q.push(imu(20)) == PushOutcome::kDuplicate);    // the released stamp
  CHECK(q.push(imu(15)) == PushOutcome::kDroppedLate);  // before its stream's last
  CHECK(q.counters(SensorStream::kImu).duplicates == 2);
  CHECK(q.counters(SensorStream::kImu).dropped_late == 1);
  // A wheel sample stamped before the released IMU sample at 20, but after the
  // wheels' own last: late, released next, counted.
  CHECK(q.push(wheel(15)) == PushOutcome::kQueued);
  CHECK(q.counters(SensorStream::kWheels).late == 1);
  const std::vector<Released> next = {{15, SensorStream::kWheels}};
  CHECK(drainReady(q) == next);
  CHECK(q.lastReleasedNs() == TimeNs(20));  // the latest released, not the late one
  CHECK(q.counters(SensorStream::kImu).received == 5);
}

TEST_CASE("TimeOrderedQueue: bounded, the earliest is released early when full", "[tools][queue]") {
  TimeOrderedQueueOptions o;
  o.window_ns = 1'000'000'000'000;  // never by the window
  o.max_samples = 4;
  TimeOrderedQueue q(o);
  for (TimeNs t = 1; t <= 4; ++t) q.push(imu(t));
  CHECK(drainReady(q).empty());
  q.push(imu(5));
  const std::vector<Released> one = {{1, SensorStream::kImu}};
  CHECK(drainReady(q) == one);
  CHECK(q.counters(SensorStream::kImu).released_early == 1);
  CHECK(q.size() == 4);
  CHECK(q.maxDepth() == 5);
}

TEST_CASE("TimeOrderedQueue: frame bound alone releases early", "[tools][queue]") {
  TimeOrderedQueueOptions o;
  o.window_ns = 1'000'000'000'000;
  o.max_frames = 1;
  TimeOrderedQueue q(o);
  q.push(frame(1));
  CHECK(drainReady(q).empty());
  q.push(imu(2));
  CHECK(drainReady(q).empty());  // one frame is within the bound
  q.push(frame(3));
  const std::vector<Released> out = {{1, SensorStream::kCamera}};
  CHECK(drainReady(q) == out);  // until one frame is left; the IMU sample waits for the window
  CHECK(q.counters(SensorStream::kCamera).released_early == 1);
  CHECK(q.counters(SensorStream::kImu).released_early == 0);
  CHECK(q.size() == 2);
}

TEST_CASE("TimeOrderedQueue: time offsets put wheels and camera on the IMU's clock", "[tools][queue]") {
  TimeOrderedQueueOptions o;
  o.wheel_offset_ns = -30;
  o.camera_offset_ns = 5;
  TimeOrderedQueue q(o);
  q.push(wheel(100));
  q.push(imu(80));
  q.push(frame(70));
  const std::vector<Released> out = {
      {70, SensorStream::kWheels}, {75, SensorStream::kCamera}, {80, SensorStream::kImu}};
  CHECK(drainAll(q) == out);
}

TEST_CASE("TimeOrderedQueue: options are checked", "[tools][queue]") {
  TimeOrderedQueueOptions o;
  o.window_ns = -1;
  CHECK_THROWS_AS(TimeOrderedQueue(o), std::invalid_argument);
  o = {};
  o.max_samples = 0;
  CHECK_THROWS_AS(TimeOrderedQueue(o), std::invalid_argument);
  o = {};
  o.max_frames = 0;
  CHECK_THROWS_AS(TimeOrderedQueue(o), std::invalid_argument);
}
