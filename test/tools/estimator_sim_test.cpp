#include <catch2/catch.hpp>

#include <cmath>

#include "core/config_file.h"
#include "support/simulated_run.h"
#include "support/temp_dir.h"
#include "tools/run/dataset_runner.h"
#include "tools/run/run_evaluation.h"
#include "tools/sim/dataset_export.h"
#include "tools/sim/simulator.h"

using namespace skidvio;

namespace {

using EndToEnd = test::SimulatedRun;

// Simulates `short` (60 s, 37 m, three terrains, slopes, slip) with seed 1,
// optionally drops the camera frames in [blackout_begin_s, blackout_end_s)
// and the IMU samples in [imu_gap_begin_s, imu_gap_end_s), and runs the
// default estimator over it.
EndToEnd runShort(const test::TempDir& dir, double blackout_begin_s = -1.0, double blackout_end_s = -1.0,
                  double imu_gap_begin_s = -1.0, double imu_gap_end_s = -1.0) {
  const SkidvioConfig robot = loadConfigFile(std::string(SKIDVIO_SOURCE_DIR) + "/config/sim_robot.yaml");
  const sim::SimulatorOptions options = sim::builtinScenario("short");
  sim::SimulatedData data = sim::simulate(robot.robot, options, 1);
  if (blackout_begin_s >= 0.0) {
    std::vector<FeatureFrame> kept;
    for (const FeatureFrame& f : data.frames)
      if (f.t_ns < fromSeconds(blackout_begin_s) || f.t_ns >= fromSeconds(blackout_end_s)) kept.push_back(f);
    data.frames = kept;
  }
  if (imu_gap_begin_s >= 0.0) {
    std::vector<ImuSample> kept;
    for (const ImuSample& s : data.imu)
      if (s.t_ns < fromSeconds(imu_gap_begin_s) || s.t_ns >= fromSeconds(imu_gap_end_s)) kept.push_back(s);
    data.imu = kept;
  }
  const std::filesystem::path dataset = dir.path() / "data";
  sim::writeSimulatedDataset(data, dataset);
  sim::writeSimulationConfig(robot, options, 1, dataset);

  return test::runDatasetFolder(dataset);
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
  for (const test::KeyframeRecord& k : r.records) {
    largest_gap = std::max(largest_gap, k.t_ns - previous);
    previous = k.t_ns;
  }
  CHECK(toSeconds(largest_gap) <= 3.0);
  INFO("ATE " << r.accuracy->ate_se3.translation_m.rmse);
  CHECK(r.accuracy->ate_se3.translation_m.rmse < 0.3);
}

namespace {

/// A run with an IMU gap ends about as well as the same run without it, and
/// stays consistent.
void checkGapRunLikeClean(const EndToEnd& clean, const EndToEnd& r) {
  REQUIRE(clean.accuracy);
  REQUIRE(r.accuracy);
  const RunAccuracy& a = *r.accuracy;
  INFO("gap: drift " << a.final_drift.norm() << " m, ATE " << a.ate_se3.translation_m.rmse << " m, rotation "
                     << a.ate_posyaw.rotation_deg.rmse << " deg, NEES " << a.nees_position << " / " << a.nees_orientation
                     << "; clean: drift " << clean.accuracy->final_drift.norm() << " m");
  CHECK(a.final_drift.norm() < 2.0 * clean.accuracy->final_drift.norm());
  CHECK(a.ate_se3.translation_m.rmse < 0.15);
  CHECK(a.ate_posyaw.rotation_deg.rmse < 1.0);
  CHECK(a.nees_orientation < 10.0);
  CHECK(a.nees_position < 15.0);
}

}  // namespace

TEST_CASE("a 1 s IMU gap while turning makes no keyframe from held readings and recovers", "[estimator][imu_gap]") {
  // 20..21 s of `short`: the end of a turn in place (-45 deg/s) and the stop.
  // Before gaps were handled, keyframes inside the gap propagated on the held
  // sample with ordinary noise, the odometry gate then rejected the wheels'
  // yaw, and the run ended 9.3 m (25 %) off, orientation NEES ~1e4. Now
  // (docs/filter_state.md "IMU gaps"): 0.129 m, NEES 5.6 / 4.3, as the clean run.
  const test::TempDir clean_dir, gap_dir;
  const EndToEnd clean = runShort(clean_dir);
  const EndToEnd r = runShort(gap_dir, -1.0, -1.0, 20.0, 21.0);
  checkGapRunLikeClean(clean, r);
  // Reported once, as silent and as bridged; nothing reset.
  const EstimatorCounters& c = r.summary.counters;
  CHECK(c.imu_gaps == 1);
  CHECK(c.keyframes_deferred > 0);
  CHECK(c.covariance_resets == 0);
  bool silent = false, bridged = false;
  for (const HealthEvent& e : r.summary.events) {
    silent |= e.what.find("IMU silent") != std::string::npos;
    bridged |= e.what.find("IMU gap of") != std::string::npos;
  }
  CHECK(silent);
  CHECK(bridged);
  // At most one keyframe from held readings: the newest deferred request
  // when the keyframe interval (1 s) ran out, at the frame of 20.9 s. The
  // request that frame makes waits for the IMU and is processed after the
  // gap; it is the frame of 20.9 s or of 21 s, depending on whether the key
  // interval is above 1 s by a few nanoseconds of t_d. So by frame stamp
  // (key - t_d, to the nearest ms): one keyframe inside the gap before
  // 20.9 s, and at most one more, the deferred one. (With t_d estimated the
  // key of the frame at 21 s lies just before it, between the held sample and
  // the first new one.)
  int inside = 0, before_last = 0;
  for (const test::KeyframeRecord& k : r.records) {
    const TimeNs stamp_ms = std::llround(toSeconds(k.t_ns - fromSeconds(k.camera_time_offset_s)) * 1e3);
    inside += stamp_ms > 20'000 && stamp_ms < 21'000;
    before_last += stamp_ms > 20'000 && stamp_ms < 20'900;
  }
  CHECK(before_last <= 1);
  CHECK(inside <= 2);
}

TEST_CASE("a 3 s IMU gap that ends on a slope onset does not leave the tilt wrong and certain", "[estimator][imu_gap]") {
  // 28..31 s of `short`: a steady turn (0.7 m/s) onto a slope, the tilt
  // changes 2.1 deg inside the gap. With the ordinary odometry roll/pitch
  // noise (0.005 rad/sqrt(m)) the clones across the gap kept the pre-gap tilt
  // (2.4 deg off, sigma 0.3 deg), gravity drove the velocity off, the gate
  // rejected the wheels from then on and the run ended 98 m off. Now
  // (filter.imu_gap.roll_pitch_per_sqrt_m, no manifold on gap clones;
  // docs/filter_state.md "IMU gaps"): 0.125 m, NEES 5.5 / 4.3.
  const test::TempDir clean_dir, gap_dir;
  const EndToEnd clean = runShort(clean_dir);
  const EndToEnd r = runShort(gap_dir, -1.0, -1.0, 28.0, 31.0);
  checkGapRunLikeClean(clean, r);
  const EstimatorCounters& c = r.summary.counters;
  CHECK(c.imu_gaps == 1);
  CHECK(c.covariance_resets == 0);
  // The wheels are not locked out after the gap: the gate rejects no more
  // intervals than on the clean run plus a few.
  INFO("odometry gated out: gap " << c.odometry_gated_out << ", clean " << clean.summary.counters.odometry_gated_out);
  CHECK(c.odometry_gated_out <= clean.summary.counters.odometry_gated_out + 10);
}
