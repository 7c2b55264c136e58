// Faults in the data that used to run away with exit 0 (issue 17): each is
// rejected, repaired or at least announced, never integrated silently.
#include <catch2/catch.hpp>

#include <algorithm>

#include "core/config_file.h"
#include "support/simulated_run.h"
#include "support/temp_dir.h"
#include "tools/run/dataset_runner.h"
#include "tools/run/run_evaluation.h"
#include "tools/sim/dataset_export.h"
#include "tools/sim/simulator.h"

using namespace skidvio;

namespace {

using Run = test::SimulatedRun;
using test::eventsContaining;

Run runData(const sim::SimulatedData& data, const test::TempDir& dir, const std::string& name,
            const std::vector<std::string>& overrides = {}) {
  const SkidvioConfig robot = loadConfigFile(std::string(SKIDVIO_SOURCE_DIR) + "/config/sim_robot.yaml");
  const std::filesystem::path dataset = dir.path() / name;
  sim::writeSimulatedDataset(data, dataset);
  sim::writeSimulationConfig(robot, sim::builtinScenario("short"), 1, dataset);
  return test::runDatasetFolder(dataset, overrides);
}

sim::SimulatedData simulateShort() {
  const SkidvioConfig robot = loadConfigFile(std::string(SKIDVIO_SOURCE_DIR) + "/config/sim_robot.yaml");
  return sim::simulate(robot.robot, sim::builtinScenario("short"), 1);
}

}  // namespace

TEST_CASE("a single 30 rad/s gyro reading is dropped and counted, and the run ends as the clean one", "[faults]") {
  const test::TempDir dir;
  sim::SimulatedData data = simulateShort();
  const Run clean = runData(data, dir, "clean");
  data.imu[20 * 200].w_m.z() = 30.0;  // one sample at 20 s, mid-drive
  const Run spike = runData(data, dir, "spike");
  REQUIRE(clean.accuracy);
  REQUIRE(spike.accuracy);
  CHECK(spike.summary.counters.imu_out_of_range == 1);
  CHECK(eventsContaining(spike.summary, "beyond the physical range") == 1);
  INFO("final drift clean " << clean.accuracy->final_drift.norm() << " m, spike " << spike.accuracy->final_drift.norm());
  CHECK(spike.accuracy->final_drift.norm() < 1.1 * clean.accuracy->final_drift.norm() + 0.01);
}

TEST_CASE("wheels stamped 0.5 s late, wheel-inertial: the divergence is detected, announced and repaired", "[faults]") {
  const test::TempDir dir;
  sim::SimulatedData data = simulateShort();
  for (WheelSample& w : data.wheels) w.t_ns += 500'000'000;
  const std::vector<std::string> wheel_inertial = {"filter.use_camera=false"};
  const Run repaired = runData(data, dir, "late", wheel_inertial);
  std::vector<std::string> detect_only = wheel_inertial;
  detect_only.push_back("filter.health.divergence_recovery=false");
  const Run unrepaired = runData(data, dir, "late_unrepaired", detect_only);
  REQUIRE(repaired.accuracy);
  const double truth_path = repaired.accuracy->path_length_m;
  INFO("path: repaired " << repaired.path_m << " m, unrepaired " << unrepaired.path_m << " m, truth " << truth_path
                         << " m; recoveries " << repaired.summary.counters.divergence_recoveries);
  CHECK(repaired.summary.counters.divergence_recoveries > 0);
  CHECK(eventsContaining(repaired.summary, "divergence:") > 0);
  // Repaired, the path stays near the true one; unrepaired it runs away
  // (1e33 m when this was written), but not unannounced.
  CHECK(repaired.path_m < 2.0 * truth_path);
  CHECK(unrepaired.summary.counters.divergence_recoveries == 0);
  CHECK(eventsContaining(unrepaired.summary, "recovery disabled") > 0);
  // The rule of issue 17: a path over 2x the wheels' has a health event.
  for (const Run* r : {&repaired, &unrepaired}) {
    if (r->path_m > 2.0 * truth_path) CHECK(eventsContaining(r->summary, "divergence:") > 0);
  }
}

TEST_CASE(
    "a stop after 5 s of wheels silent and a 0.4 m/s^2 accelerometer offset, wheel-inertial: the still update's gate "
    "repairs it",
    "[faults]") {
  // The filter reaches the stop at ~1 m/s while the IMU and the wheels are
  // still; updating through that innovation is what made two wheel-inertial
  // paper-loop runs run away (docs/health.md "A still robot the filter thinks
  // moving"). The stop of `short` seed 1 is at 21.5-24.7 s.
  const test::TempDir dir;
  sim::SimulatedData data = simulateShort();
  const std::vector<std::string> wheel_inertial = {"filter.use_camera=false"};
  const Run clean = runData(data, dir, "clean", wheel_inertial);
  auto before_stop = [](TimeNs t) { return t >= fromSeconds(16.0) && t < fromSeconds(21.0); };
  for (ImuSample& s : data.imu)
    if (before_stop(s.t_ns)) s.a_m.x() += 0.4;
  data.wheels.erase(std::remove_if(data.wheels.begin(), data.wheels.end(),
                                   [&](const WheelSample& w) { return before_stop(w.t_ns); }),
                    data.wheels.end());
  const Run faulted = runData(data, dir, "moving_at_stop", wheel_inertial);
  REQUIRE(faulted.accuracy);
  INFO("path " << faulted.path_m << " m, truth " << faulted.accuracy->path_length_m << " m");
  CHECK(eventsContaining(clean.summary, "still by the IMU and the wheels") == 0);
  CHECK(eventsContaining(faulted.summary, "still by the IMU and the wheels") == 1);
  CHECK(faulted.summary.counters.divergence_recoveries >= 1);
  CHECK(faulted.path_m < 1.2 * faulted.accuracy->path_length_m);
}

#ifdef SKIDVIO_HAVE_CERES
TEST_CASE("the BA announces a path the raw wheels cannot explain: wheel speeds 5x the motion", "[faults][ba]") {
  // The BA follows with alphas of 0.2 (its path stays right), but a path
  // 0.2x the raw wheels' is no robot's slip: a collapsed estimate looks the
  // same (docs/health.md "A path the wheels cannot explain").
  const test::TempDir dir;
  sim::SimulatedData data = simulateShort();
  const Run clean = runData(data, dir, "clean", {"estimator=ba"});
  for (WheelSample& w : data.wheels) {
    w.v_left *= 5.0;
    w.v_right *= 5.0;
  }
  const Run scaled = runData(data, dir, "wheels_5x", {"estimator=ba"});
  CHECK(eventsContaining(clean.summary, "path scale:") == 0);
  CHECK(eventsContaining(scaled.summary, "path scale:") > 0);
}
#endif
