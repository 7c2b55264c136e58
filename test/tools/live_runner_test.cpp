// The live path of the ROS node (tools/run/live_runner.h) against `run`:
// samples that arrive out of order, within the latency window, give the
// keyframe estimates of the offline run bit for bit.
#include <catch2/catch.hpp>

#include <algorithm>
#include <iterator>
#include <map>
#include <random>
#include <vector>

#include "core/config_file.h"
#include "core/dataset.h"
#include "support/temp_dir.h"
#include "tools/run/dataset_runner.h"
#include "tools/run/live_runner.h"
#include "tools/sim/dataset_export.h"
#include "tools/sim/simulator.h"

using namespace skidvio;

namespace {

struct Arrival {
  TimeNs arrival_ns;
  SensorSample sample;
};

// The dataset's samples as a robot's drivers might deliver them: each
// stream late by its own transport delay, with jitter (fixed seed).
std::vector<Arrival> arrivalsOf(const Dataset& dataset, TimeNs imu_delay_ns, TimeNs camera_delay_ns) {
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<TimeNs> jitter(0, 10'000'000);
  std::vector<Arrival> out;
  for (const ImuSample& s : dataset.openImu().readAll()) out.push_back({s.t_ns + imu_delay_ns + jitter(rng), s});
  for (const WheelSample& s : dataset.openWheels().readAll()) out.push_back({s.t_ns + jitter(rng), s});
  TracksReader tracks = dataset.openTracks();
  FeatureFrame f;
  while (tracks.next(f)) {
    CameraSample c;
    c.t_ns = f.t_ns;
    c.tracks = f;
    out.push_back({f.t_ns + camera_delay_ns + jitter(rng), c});
  }
  std::stable_sort(out.begin(), out.end(), [](const Arrival& a, const Arrival& b) { return a.arrival_ns < b.arrival_ns; });
  return out;
}

// A simulated `short` cut to duration_s, written as a dataset folder with its config.
std::filesystem::path simulatedDataset(const test::TempDir& dir, std::uint64_t seed, double duration_s) {
  const SkidvioConfig robot = loadConfigFile(std::string(SKIDVIO_SOURCE_DIR) + "/config/sim_robot.yaml");
  sim::SimulatorOptions scenario = sim::builtinScenario("short");
  scenario.max_duration_s = duration_s;
  const std::filesystem::path path = dir.path() / "data";
  sim::writeSimulatedDataset(sim::simulate(robot.robot, scenario, seed), path);
  sim::writeSimulationConfig(robot, scenario, seed, path);
  return path;
}

bool sameEstimate(const KeyframeEstimate& a, const KeyframeEstimate& b) {
  return a.t_ns == b.t_ns && a.T_G_O.p == b.T_G_O.p && a.T_G_O.R == b.T_G_O.R && a.P_O == b.P_O && a.xi == b.xi &&
         a.xi_sigma == b.xi_sigma && a.v_G_I == b.v_G_I && a.b_g == b.b_g && a.b_a == b.b_a;
}

}  // namespace

TEST_CASE("live: out-of-order arrivals within the window give run's keyframes bit for bit", "[tools][live]") {
  const test::TempDir dir;
  const std::filesystem::path path = simulatedDataset(dir, 1, 25.0);
  RunConfig config = loadRunConfig((path / "config.yaml").string());
  // The look-ahead differs from run's pose by the corrections of the updates
  // still queued. The 5 cm bound below is their size with a fixed camera
  // offset; with t_d estimated the correction as the robot starts at 15.6 s
  // is 7.7 cm (3.7 cm fixed), so there the bound is that of the corrections
  // run's own IMU-rate poses show.
  const bool estimate_t_d = GENERATE(false, true);
  config.filter.camera_time_offset.estimate = estimate_t_d;
  INFO("filter.camera_time_offset.estimate " << estimate_t_d);

  std::vector<KeyframeEstimate> offline;
  std::map<TimeNs, StampedPose> offline_imu_rate;
  RunCallbacks callbacks;
  callbacks.on_keyframe = [&](const KeyframeEstimate& e) { offline.push_back(e); };
  callbacks.on_imu_pose = [&](const StampedPose& T) { offline_imu_rate[T.t_ns] = T; };
  runDataset(path.string(), config, CameraSource::kTracks, callbacks);
  REQUIRE(offline.size() > 50);

  // IMU 25 ms late (the Husky bag's), camera 60 ms: the 0.1 s window covers both.
  const Dataset dataset(path);
  const std::vector<Arrival> arrivals = arrivalsOf(dataset, 25'000'000, 60'000'000);
  std::vector<KeyframeEstimate> live;
  LiveOptions options;
  options.window_s = 0.1;
  LiveRunner runner(config, CameraFeed::kTracks, options, {[&](const KeyframeEstimate& e) { live.push_back(e); }, {}, {}});
  TimeNs newest_imu = -1;
  long predictions = 0;
  double worst_m = 0.0;
  std::vector<double> ahead_m, behind_m;
  for (const Arrival& a : arrivals) {
    const bool is_imu = streamOf(a.sample) == SensorStream::kImu;
    const TimeNs t = stampOf(a.sample);
    REQUIRE(runner.add(a.sample) == PushOutcome::kQueued);
    if (!is_imu || t <= newest_imu) continue;
    newest_imu = t;
    // The pose at this IMU sample right away, without waiting for the window:
    // the offline filter's pose there, up to the keyframe updates still queued.
    const std::optional<ImuRatePrediction> p = runner.predictNewest();
    if (!p) continue;
    REQUIRE(p->t_ns == t);
    ++predictions;
    const auto it = offline_imu_rate.find(t);
    REQUIRE(it != offline_imu_rate.end());
    const double d = (p->T_G_O.p - it->second.T.p).norm();
    worst_m = std::max(worst_m, d);
    ahead_m.push_back(d);
    // What waiting for the window would be off by: the motion over the window.
    const auto window_ago = offline_imu_rate.lower_bound(t - 100'000'000);
    behind_m.push_back((window_ago->second.T.p - it->second.T.p).norm());
    CHECK(p->P_O.diagonal().minCoeff() > 0.0);
  }
  runner.finish();

  REQUIRE(live.size() == offline.size());
  for (std::size_t k = 0; k < live.size(); ++k) {
    INFO("keyframe " << k << " at " << live[k].t_ns);
    REQUIRE(sameEstimate(live[k], offline[k]));
  }
  for (SensorStream s : {SensorStream::kImu, SensorStream::kWheels, SensorStream::kCamera}) {
    CHECK(runner.queue().counters(s).late == 0);
    CHECK(runner.queue().counters(s).released_early == 0);
  }
  // One pose per IMU sample that arrives after every earlier one (the jitter
  // reorders about one in eight of the 5 ms-spaced samples).
  CHECK(predictions > 0.8 * static_cast<double>(offline_imu_rate.size()));
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  INFO("look-ahead pose against run's IMU-rate pose: median " << median(ahead_m) << " m, largest " << worst_m
                                                               << " m; motion over the window: median "
                                                               << median(behind_m) << " m");
  // A keyframe's correction shows in run's IMU-rate poses as a jump of the
  // second difference; at most two keyframes fit in the 0.1 s window.
  double largest_correction_m = 0.0;
  for (auto c = std::next(offline_imu_rate.begin()); std::next(c) != offline_imu_rate.end(); ++c) {
    const Vec3 second = std::next(c)->second.T.p - 2.0 * c->second.T.p + std::prev(c)->second.T.p;
    largest_correction_m = std::max(largest_correction_m, second.norm());
  }
  INFO("largest correction in run's IMU-rate poses " << largest_correction_m << " m");
  CHECK(worst_m <= 2.0 * largest_correction_m);
  if (!estimate_t_d) CHECK(worst_m < 0.05);
  CHECK(median(ahead_m) < 0.1 * median(behind_m));
}

TEST_CASE("live: a window shorter than the delays degrades, counted, and still estimates", "[tools][live]") {
  const test::TempDir dir;
  const std::filesystem::path path = simulatedDataset(dir, 2, 20.0);
  const RunConfig config = loadRunConfig((path / "config.yaml").string());
  const Dataset dataset(path);
  LiveOptions options;
  options.window_s = 0.0;  // everything is late but the newest stream
  long keyframes = 0;
  LiveRunner runner(config, CameraFeed::kTracks, options, {[&](const KeyframeEstimate&) { ++keyframes; }, {}, {}});
  for (const Arrival& a : arrivalsOf(dataset, 25'000'000, 60'000'000)) runner.add(a.sample);
  runner.finish();
  const QueueStreamCounters& imu = runner.queue().counters(SensorStream::kImu);
  const QueueStreamCounters& camera = runner.queue().counters(SensorStream::kCamera);
  CHECK(imu.late + camera.late > 100);
  CHECK(keyframes > 20);
  CHECK(runner.pipeline().estimator().counters().update_failures == 0);
}

TEST_CASE("live: unusable options are errors", "[tools][live]") {
  const RunConfig config = loadRunConfig(std::string(SKIDVIO_SOURCE_DIR) + "/config/sim_robot.yaml");
  LiveOptions options;
  options.window_s = -0.1;
  CHECK_THROWS_AS(LiveRunner(config, CameraFeed::kTracks, options, {}), std::invalid_argument);
  options = {};
  options.max_queued_frames = 0;
  CHECK_THROWS_AS(LiveRunner(config, CameraFeed::kTracks, options, {}), std::invalid_argument);
}
