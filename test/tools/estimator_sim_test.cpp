#include <catch2/catch.hpp>

#include "core/config_file.h"
#include "support/temp_dir.h"
#include "tools/run/dataset_runner.h"
#include "tools/run/run_evaluation.h"
#include "tools/sim/dataset_export.h"
#include "tools/sim/simulator.h"

using namespace skidvio;

namespace {

struct EndToEnd {
  RunSummary summary;
  std::vector<KeyframeRecord> records;
  std::optional<RunAccuracy> accuracy;
};

// Simulates `short` (60 s, 37 m, three terrains, slopes, slip) with seed 1,
// optionally drops the camera frames in [blackout_begin_s, blackout_end_s),
// and runs the default estimator over it.
EndToEnd runShort(const test::TempDir& dir, double blackout_begin_s = -1.0, double blackout_end_s = -1.0) {
  const SkidvioConfig robot = loadConfigFile(std::string(SKIDVIO_SOURCE_DIR) + "/config/sim_robot.yaml");
  const sim::SimulatorOptions options = sim::builtinScenario("short");
  sim::SimulatedData data = sim::simulate(robot.robot, options, 1);
  if (blackout_begin_s >= 0.0) {
    std::vector<FeatureFrame> kept;
    for (const FeatureFrame& f : data.frames)
      if (f.t_ns < fromSeconds(blackout_begin_s) || f.t_ns >= fromSeconds(blackout_end_s)) kept.push_back(f);
    data.frames = kept;
  }
  const std::filesystem::path dataset = dir.path() / "data";
  sim::writeSimulatedDataset(data, dataset);
  sim::writeSimulationConfig(robot, options, 1, dataset);

  const RunConfig config = loadRunConfig((dataset / "config.yaml").string());
  EndToEnd out;
  RunCallbacks callbacks;
  callbacks.on_keyframe = [&](const KeyframeEstimate& e) { out.records.push_back(keyframeRecord(e)); };
  out.summary = runDataset(dataset.string(), config, CameraSource::kAuto, callbacks);
  out.accuracy = evaluateRun(out.records, dataset.string());
  return out;
}

}  // namespace

TEST_CASE("estimator on a simulated skid-steer run: accuracy bounds and a parked stop", "[estimator]") {
  const test::TempDir dir;
  const EndToEnd r = runShort(dir);
  REQUIRE(r.accuracy);
  const RunAccuracy& a = *r.accuracy;
  INFO("ATE " << a.ate_se3.translation_m.rmse << " m, drift " << a.final_drift.norm() << " m over " << a.path_length_m
              << " m, NEES " << a.nees_position << " / " << a.nees_orientation);
  // Regression bounds with margin over what this commit measured (0.07 m,
  // 0.38 %, NEES 6.0 / 4.5, see the session note); NEES is not yet near 3.
  CHECK(a.ate_se3.translation_m.rmse < 0.15);
  CHECK(a.final_drift.norm() / a.path_length_m < 0.01);
  CHECK(a.nees_orientation < 10.0);
  CHECK(r.summary.counters.covariance_resets == 0);
  CHECK(r.summary.counters.update_failures == 0);
  // The script's stop is handled by zero-velocity updates, and frames between
  // keyframes are never processed.
  CHECK(r.summary.counters.zero_velocity_updates > 0);
  CHECK(r.summary.counters.frames_skipped > 100);
  // xi ends near the truth of the last terrain.
  REQUIRE(a.xi);
  CHECK(a.xi->rmse(XiIndex::alpha_l) < 0.1);
  CHECK(a.xi->rmse(XiIndex::alpha_r) < 0.1);
}

TEST_CASE("a 10 s camera blackout falls back to wheel-inertial keyframes and recovers", "[estimator]") {
  const test::TempDir dir;
  const EndToEnd r = runShort(dir, 20.0, 30.0);
  REQUIRE(r.accuracy);
  const EstimatorCounters& c = r.summary.counters;
  CHECK(c.camera_blackouts == 1);
  CHECK(c.wheel_keyframes > 10);
  bool reported = false, back = false;
  for (const HealthEvent& e : r.summary.events) {
    reported |= e.what.find("camera silent") != std::string::npos;
    back |= e.what.find("camera back") != std::string::npos;
  }
  CHECK(reported);
  CHECK(back);
  // Keyframes continue through the blackout: no gap longer than the policy's max interval.
  TimeNs previous = r.records.front().t_ns, largest_gap = 0;
  for (const KeyframeRecord& k : r.records) {
    largest_gap = std::max(largest_gap, k.t_ns - previous);
    previous = k.t_ns;
  }
  CHECK(toSeconds(largest_gap) <= 3.0);
  INFO("ATE " << r.accuracy->ate_se3.translation_m.rmse);
  CHECK(r.accuracy->ate_se3.translation_m.rmse < 0.3);
}
