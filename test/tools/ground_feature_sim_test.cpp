// Ground features give a monocular VIO its scale (filter/ground_feature.h,
// docs/msckf_update.md "Ground features"). With an accelerometer 25x noisier
// than the built-in one and no wheels, the camera and the IMU alone get the
// path's length wrong by tens of percent (docs/robots.md "Session 16": 1.55-2.01
// on paper-loop); with the camera's known height over ground points, the
// length comes within a few percent. The scale is measured as the sum of
// |displacement| over 5 s windows, estimate over truth.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/config_file.h"
#include "support/simulated_dataset.h"
#include "support/temp_dir.h"
#include "tools/run/dataset_runner.h"

using namespace skidvio;

namespace {

/// The position of the truth (T_G_O) nearest in time to t.
Vec3 truthAt(const std::vector<StampedPose>& truth, TimeNs t) {
  const auto it = std::lower_bound(truth.begin(), truth.end(), t,
                                   [](const StampedPose& s, TimeNs value) { return s.t_ns < value; });
  if (it == truth.end()) return truth.back().T.p;
  if (it == truth.begin()) return it->T.p;
  return (t - std::prev(it)->t_ns < it->t_ns - t) ? std::prev(it)->T.p : it->T.p;
}

struct ScaleRun {
  double scale = 0.0;  ///< path length over 5 s windows, estimate / truth
  long ground_rows = 0;
  RunSummary summary;
};

/// The built-in robot (modified by `robot`) on `short`, simulated with
/// `seed`, run with the config `overrides`.
ScaleRun runShort(const SkidvioConfig& robot, std::uint64_t seed, const std::vector<std::string>& overrides) {
  const sim::SimulatorOptions scenario = sim::builtinScenario("short");
  const test::TempDir dir;
  const std::filesystem::path dataset = dir.path() / "data";
  const sim::SimulatedData data = test::writeDataset(robot, scenario, seed, dataset);
  const RunConfig config = loadRunConfig((dataset / "config.yaml").string(), overrides);
  std::vector<std::pair<TimeNs, Vec3>> path;
  RunCallbacks callbacks;
  callbacks.on_keyframe = [&](const KeyframeEstimate& e) { path.emplace_back(e.t_ns, e.T_G_O.p); };
  ScaleRun out;
  out.summary = runDataset(dataset.string(), config, CameraSource::kAuto, callbacks);
  out.ground_rows = out.summary.counters.msckf_ground_rows;
  double estimated = 0.0, truth = 0.0;
  std::size_t start = 0;
  for (std::size_t k = 1; k < path.size(); ++k) {
    if (path[k].first - path[start].first < fromSeconds(5.0)) continue;
    estimated += (path[k].second - path[start].second).norm();
    truth += (truthAt(data.groundtruth, path[k].first) - truthAt(data.groundtruth, path[start].first)).norm();
    start = k;
  }
  REQUIRE(truth > 10.0);
  out.scale = estimated / truth;
  return out;
}

SkidvioConfig builtinRobot() { return loadConfigFile(std::string(SKIDVIO_SOURCE_DIR) + "/config/sim_robot.yaml"); }

ScaleRun runVio(std::uint64_t seed, bool ground_features) {
  SkidvioConfig robot = builtinRobot();
  robot.robot.imu.accelerometer_noise_density *= 25.0;
  robot.robot.imu.accelerometer_random_walk *= 25.0;
  return runShort(robot, seed,
                  {"filter.use_wheels=false",
                   std::string("filter.msckf.ground_features.enabled=") + (ground_features ? "true" : "false")});
}

}  // namespace

TEST_CASE("ground features hold the scale of a monocular VIO with a noisy accelerometer", "[estimator][ground]") {
  for (const std::uint64_t seed : {71u, 72u}) {
    const ScaleRun without = runVio(seed, false);
    const ScaleRun with = runVio(seed, true);
    WARN("seed " << seed << ": path scale " << without.scale << " without ground rows, " << with.scale << " with "
                 << with.ground_rows);
    CHECK(without.ground_rows == 0);
    CHECK(with.ground_rows > 100);
    CHECK(std::abs(with.scale - 1.0) < 0.05);
    CHECK(std::abs(with.scale - 1.0) < 0.5 * std::abs(without.scale - 1.0));
  }
}

TEST_CASE("a calibration that puts the camera under the ground turns the ground rows off, and says so",
          "[estimator][ground]") {
  // T_I_O with the odometer frame 0.2 m above the IMU: the built-in camera
  // (0.1 m above the IMU) is then 0.1 m under the ground plane.
  const SkidvioConfig robot = builtinRobot();
  sim::SimulatorOptions scenario = sim::builtinScenario("short");
  scenario.max_duration_s = 20.0;
  const test::TempDir dir;
  const std::filesystem::path dataset = dir.path() / "data";
  test::writeDataset(robot, scenario, 73, dataset);
  const RunConfig config = loadRunConfig((dataset / "config.yaml").string(),
                                         {"T_I_O=[[1,0,0,-0.05],[0,1,0,0],[0,0,1,0.2],[0,0,0,1]]"});
  const RunSummary summary = runDataset(dataset.string(), config, CameraSource::kAuto, {});
  CHECK(summary.counters.msckf_ground_rows == 0);
  CHECK_FALSE(summary.ground_rows);
  CHECK(summary.camera_over_ground_m == Approx(-0.1).margin(1e-9));
  bool said = false;
  for (const HealthEvent& e : summary.events) said |= e.what.find("ground rows off") != std::string::npos;
  CHECK(said);
}

TEST_CASE("the ground offset finds a T_I_O 2 cm off in height and takes the scale error out of the rows",
          "[estimator][ground]") {
  // The filter's odometer frame 2 cm under the simulator's (T_I_O z -0.22
  // against -0.20): the ground is then 2 cm above O's plane.
  const std::string low_O = "T_I_O=[[1,0,0,-0.05],[0,1,0,0],[0,0,1,-0.22],[0,0,0,1]]";
  for (const std::uint64_t seed : {74u, 75u}) {
    const ScaleRun exact = runShort(builtinRobot(), seed, {});
    const ScaleRun taken = runShort(builtinRobot(), seed, {low_O});
    const ScaleRun estimated =
        runShort(builtinRobot(), seed,
                 {low_O, "filter.msckf.ground_features.estimate_offset=true",
                  "filter.msckf.ground_features.offset_sigma_m=0.02"});  // a wide prior: the data must find it
    const RunSummary& s = estimated.summary;
    WARN("seed " << seed << ": path scale " << exact.scale << " with T_I_O right, " << taken.scale
                 << " 2 cm off, " << estimated.scale << " 2 cm off with the offset estimated: " << s.ground_offset_m
                 << " m, sigma " << s.ground_offset_sigma_m);
    CHECK(taken.summary.ground_offset_sigma_m == 0.0);  // not estimated unless asked
    REQUIRE(s.ground_offset_sigma_m > 0.0);
    CHECK(s.ground_offset_sigma_m < 0.5 * 0.02);  // learned: under half the prior
    CHECK(std::abs(s.ground_offset_m - 0.02) < 3.0 * s.ground_offset_sigma_m + 0.002);
    CHECK(std::abs(estimated.scale - 1.0) < std::abs(taken.scale - 1.0));  // 60 s: other errors are as large
    CHECK(estimated.ground_rows > 100);
  }
}
