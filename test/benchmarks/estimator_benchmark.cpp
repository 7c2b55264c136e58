// Cost of the estimator on this machine (issue 4): the MSCKF update with the
// default window (11 clones, 40 features) and a whole simulated run fed from
// memory, reported per keyframe. Run on one core:
//   build/bin/bench_estimator --benchmark_repetitions=10
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <random>

#include "core/config_file.h"
#include "filter/estimator_config.h"
#include "filter/msckf_updater.h"
#include "filter/msckf_test_scene.h"
#include "support/time_ordered_feed.h"
#include "tools/sim/simulator.h"

using namespace skidvio;

namespace {

// Quantile q in [0, 1] of `v` (nearest rank; v is reordered).
double quantile(std::vector<double>& v, double q) {
  if (v.empty()) return 0.0;
  const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())));
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}

// CPU time of this thread, ms: on a machine shared with other jobs the wall
// time of one iteration includes waiting for a core; this does not.
double threadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

// Median and 99th percentile counters (ms) of per-call samples.
void quantileCounters(benchmark::State& st, const std::string& name, std::vector<double> samples_ms) {
  st.counters[name + "_p50_ms"] = quantile(samples_ms, 0.5);
  st.counters[name + "_p99_ms"] = quantile(samples_ms, 0.99);
}

// A state with `clones` clones along a robot-like path, and `features`
// tracks seen in every clone with 1 px noise at f = 400 px.
struct MsckfScene {
  std::unique_ptr<State> state;
  std::vector<FeatureTrack> tracks;
  Pose T_I_C = test::forwardCameraExtrinsics();
};

MsckfScene makeScene(int clones, int features) {
  std::mt19937 rng(7);
  const std::vector<Pose> T_G_I = test::cloneWindow(rng, clones, 0.2);
  MsckfScene scene;
  std::vector<TimeNs> times;
  scene.state = std::make_unique<State>(test::stateWithClones(T_G_I, &times));
  for (int i = 0; i < features; ++i) {
    const Vec3 p_G_f = test::visiblePoint(rng, T_G_I, scene.T_I_C, 2.0, 20.0);
    const std::vector<CloneObservation> obs = test::observe(T_G_I, scene.T_I_C, p_G_f, &rng, 1.0 / 400.0);
    FeatureTrack track;
    track.id = i;
    track.clone_times = times;
    for (const CloneObservation& o : obs) track.xy.push_back(o.xy);
    scene.tracks.push_back(track);
  }
  return scene;
}

void BM_MsckfUpdate(benchmark::State& st) {
  const MsckfScene scene = makeScene(static_cast<int>(st.range(0)), static_cast<int>(st.range(1)));
  MsckfOptions options;
  options.max_features = static_cast<int>(st.range(1));
  // Third argument: percent of the clone columns up to which the rows are stacked (Kalman form).
  if (st.range(2) >= 0) options.stacked_rows_fraction = 0.01 * static_cast<double>(st.range(2));
  const MsckfUpdater updater(options, scene.T_I_C, 400.0);
  int used = 0;
  std::vector<double> wall_ms, cpu_ms;
  for (auto _ : st) {
    st.PauseTiming();
    State state = *scene.state;
    std::vector<FeatureTrack> tracks = scene.tracks;
    st.ResumeTiming();
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = threadCpuMs();
    used = updater.update(state, std::move(tracks)).used;
    cpu_ms.push_back(threadCpuMs() - c0);
    wall_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    benchmark::DoNotOptimize(state);
  }
  st.counters["features_used"] = used;
  // Per call (= per keyframe): median and 99th percentile, wall and CPU.
  quantileCounters(st, "wall", std::move(wall_ms));
  quantileCounters(st, "cpu", std::move(cpu_ms));
}
BENCHMARK(BM_MsckfUpdate)
    ->Args({11, 40, -1})
    ->Args({11, 20, -1})
    ->Args({15, 40, -1})
    // The form's crossover in the default window (docs/msckf_update.md "Two forms"):
    // 0 = normal equations, 1000 = stacked rows whenever they fit.
    ->ArgsProduct({{20}, {1, 2, 3, 4, 6, 8}, {0, 1000}})
    ->Unit(benchmark::kMillisecond);

// The whole estimator on the simulated `short` run (60 s of data), fed from
// memory: the per-keyframe counter is the mean cost of a keyframe including
// everything between keyframes (propagation, skipped frames, ZUPTs).
void BM_EstimatorShortRun(benchmark::State& st) {
  static const SkidvioConfig robot = loadConfigFile(std::string(SKIDVIO_SOURCE_DIR) + "/config/sim_robot.yaml");
  static const sim::SimulatedData data = sim::simulate(robot.robot, sim::builtinScenario("short"), 1);
  EstimatorOptions options;
  applyRobotConfig(robot.robot, options);
  const Calibration calib = calibrationFromRobot(robot.robot);
  long keyframes = 0;
  std::vector<double> total_ms, msckf_ms;
  for (auto _ : st) {
    Estimator estimator(options, calib);
    const auto take = [&] {
      for (const KeyframeEstimate& e : estimator.takeEstimates()) {
        total_ms.push_back(e.timing.total_ms);
        msckf_ms.push_back(e.timing.msckf_ms);
      }
    };
    test::feedInTimeOrder(
        data, [&](const ImuSample& s, std::size_t) { estimator.addImu(s); take(); },
        [&](const WheelSample& s, std::size_t) { estimator.addWheel(s); take(); },
        [&](const FeatureFrame& s, std::size_t) { estimator.addFrame(s); take(); });
    estimator.finish();
    for (const KeyframeEstimate& e : estimator.takeEstimates()) {
      total_ms.push_back(e.timing.total_ms);
      msckf_ms.push_back(e.timing.msckf_ms);
    }
    keyframes = estimator.counters().keyframes;
  }
  st.counters["keyframes"] = static_cast<double>(keyframes);
  // Seconds per keyframe (printed with an SI prefix, e.g. 677u = 0.677 ms).
  st.counters["s_per_keyframe"] = benchmark::Counter(
      static_cast<double>(keyframes), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  st.counters["realtime_factor"] = benchmark::Counter(60.0, benchmark::Counter::kIsIterationInvariantRate);
  // Filter time of one keyframe as the estimator measures it (wall clock).
  quantileCounters(st, "keyframe", std::move(total_ms));
  quantileCounters(st, "msckf", std::move(msckf_ms));
}
BENCHMARK(BM_EstimatorShortRun)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
