// Limits from the data and time offsets, end to end on the simulator: a robot
// whose sensors run at rates its config does not state, and a wheel stream
// stamped late.
#include <catch2/catch.hpp>

#include "core/config_file.h"
#include "core/dataset.h"
#include "support/simulated_run.h"
#include "support/temp_dir.h"
#include "tools/run/dataset_runner.h"
#include "tools/run/run_evaluation.h"
#include "tools/run/wheel_time_offset.h"
#include "tools/sim/dataset_export.h"
#include "tools/sim/simulator.h"

using namespace skidvio;

namespace {

using Run = test::SimulatedRun;

Run runDatasetWith(const std::filesystem::path& dataset, const std::vector<std::string>& overrides) {
  return test::runDatasetFolder(dataset, overrides);
}

bool hasEvent(const RunSummary& s, const std::string& text) { return test::eventsContaining(s, text) > 0; }

// `short` seed 1 of the simulated robot with its IMU and wheels at the given
// rates, written with the config the simulator used.
std::filesystem::path simulateShort(const test::TempDir& dir, double imu_hz, double wheel_hz) {
  SkidvioConfig robot = loadConfigFile(std::string(SKIDVIO_SOURCE_DIR) + "/config/sim_robot.yaml");
  robot.robot.imu.rate_hz = imu_hz;
  robot.robot.wheels.rate_hz = wheel_hz;
  const sim::SimulatorOptions options = sim::builtinScenario("short");
  const sim::SimulatedData data = sim::simulate(robot.robot, options, 1);
  const std::filesystem::path dataset = dir.path() / "data";
  sim::writeSimulatedDataset(data, dataset);
  sim::writeSimulationConfig(robot, options, 1, dataset);
  return dataset;
}

}  // namespace

TEST_CASE("a 30 Hz IMU and 8 Hz wheels under a 200 / 100 Hz config are neither gaps nor skipped", "[estimator][sampling]") {
  const test::TempDir dir;
  const std::filesystem::path dataset = simulateShort(dir, 30.0, 8.0);
  // The config a user pasted from another robot: the rates are wrong.
  const Run r = runDatasetWith(dataset, {"imu.rate_hz=200", "wheels.rate_hz=100"});
  const EstimatorCounters& c = r.summary.counters;
  CHECK(c.imu_gaps == 0);
  CHECK(c.odometry_gaps == 0);
  CHECK(c.odometry_applied > 0.8 * static_cast<double>(c.keyframes));
  CHECK(hasEvent(r.summary, "imu0: measured rate"));
  CHECK(hasEvent(r.summary, "wheel0: measured rate"));
  // With the old fixed limits (25 ms, 0.1 s) every IMU step was a gap and
  // most odometry intervals were skipped: the limits are what this is about.
  const Run fixed = runDatasetWith(dataset, {"imu.rate_hz=200", "wheels.rate_hz=100", "filter.imu_gap.max_gap_s=0.025",
                                             "filter.odometry.max_sample_gap_s=0.1"});
  CHECK(fixed.summary.counters.imu_gaps > 10);
  CHECK(fixed.summary.counters.odometry_gaps > 10);
}

TEST_CASE("a wheel stream stamped 0.3 s late and wheels.time_offset_s = -0.3 give the clean run exactly", "[estimator][time_offset]") {
  const test::TempDir dir;
  const std::filesystem::path dataset = simulateShort(dir, 200.0, 100.0);
  const Run clean = runDatasetWith(dataset, {});

  // Re-stamp wheel0 0.3 s late, as smoothed controller odometry would be.
  const Dataset d(dataset);
  std::vector<WheelSample> wheels;
  WheelReader reader = d.openWheels();
  for (WheelSample w; reader.next(w);) wheels.push_back(w);
  for (WheelSample& w : wheels) w.t_ns += 300'000'000;
  {
    WheelWriter out(dataset / "wheel0" / "data.csv");
    for (const WheelSample& w : wheels) out.write(w);
    out.close();
  }

  const Run late = runDatasetWith(dataset, {});
  // The run report measures the lag from the yaw rates on the recorded stamps.
  const Dataset recorded(dataset);
  const std::optional<WheelTimeOffset> measured = measureWheelTimeOffset(
      recorded.openImu().readAll(), recorded.openWheels().readAll(), loadRunConfig((dataset / "config.yaml").string()));
  REQUIRE(measured);
  CHECK(measured->reliable);
  CHECK(measured->measured_s == Approx(-0.3).margin(0.03));
  const Run corrected = runDatasetWith(dataset, {"wheels.time_offset_s=-0.3"});
  REQUIRE(clean.records.size() == corrected.records.size());
  for (std::size_t k = 0; k < clean.records.size(); ++k) {
    CHECK(clean.records[k].t_ns == corrected.records[k].t_ns);
    CHECK(clean.records[k].T_G_O.p == corrected.records[k].T_G_O.p);
  }
  REQUIRE(clean.accuracy);
  REQUIRE(late.accuracy);
  // Uncorrected, the lag shows: the wheels disagree with the IMU in every
  // acceleration and turn, and the gate rejects them.
  INFO("odometry rejected: clean " << clean.summary.counters.odometry_gated_out << ", late "
                                   << late.summary.counters.odometry_gated_out);
  CHECK(late.summary.counters.odometry_gated_out > 2 * clean.summary.counters.odometry_gated_out + 5);
}
