// wheels.time_offset_from_data (docs/config.md "wheels:"): a dataset run
// measures the wheel-IMU offset from the yaw rates before it starts and uses
// it. The simulated wheel stream is a 0.6 s moving average (a lag of about
// 0.3 s) that the config does not know. (On by default; the first run turns it off.)
#include <catch2/catch.hpp>

#include <cmath>

#include "core/config_file.h"
#include "core/text_file.h"
#include "support/temp_dir.h"
#include "tools/run/variant_run.h"
#include "tools/sim/dataset_export.h"
#include "tools/sim/simulator.h"

using namespace skidvio;

TEST_CASE("a run with wheels.time_offset_from_data uses the offset the yaw rates show", "[run][wheels]") {
  const SkidvioConfig robot = loadConfigFile(std::string(SKIDVIO_SOURCE_DIR) + "/config/sim_robot.yaml");
  sim::SimulatorOptions scenario = sim::builtinScenario("short");
  scenario.max_duration_s = 30.0;
  scenario.sensors.wheel_smoothing_s = 0.6;
  const test::TempDir dir;
  const std::filesystem::path dataset = dir.path() / "data";
  sim::writeSimulatedDataset(sim::simulate(robot.robot, scenario, 4), dataset);
  sim::writeSimulationConfig(robot, scenario, 4, dataset);
  const std::string config_path = (dataset / "config.yaml").string();

  const VariantResult off =
      runIntoFolder(dataset, loadRunConfig(config_path, {"filter.use_camera=false", "wheels.time_offset_from_data=false"}),
                    CameraSource::kNone, dir.path() / "off");
  const VariantResult on = runIntoFolder(
      dataset, loadRunConfig(config_path, {"filter.use_camera=false", "wheels.time_offset_from_data=true"}),
      CameraSource::kNone, dir.path() / "on");
  REQUIRE(off.wheel_time_offset);
  REQUIRE(on.wheel_time_offset);
  CHECK_FALSE(off.wheel_time_offset->applied);
  CHECK(on.wheel_time_offset->applied);
  const double measured = on.wheel_time_offset->measured_s;
  CHECK(measured == Approx(-0.3).margin(0.05));  // half the window
  // The run used it: config_used.yaml holds it, and the report says so.
  const RunConfig used = loadRunConfig((dir.path() / "on" / "config_used.yaml").string());
  CHECK(used.base.robot.wheels.time_offset_s == Approx(measured).margin(1e-9));
  CHECK_THAT(on.report_markdown, Catch::Contains("the measurement was used instead"));
  CHECK_THAT(off.report_markdown, Catch::Contains("differs from the data"));
  // And it is better for it: the wheel-inertial run with the lag put right drifts less.
  REQUIRE(off.accuracy);
  REQUIRE(on.accuracy);
  WARN("final drift " << off.accuracy->final_drift.norm() << " m without, " << on.accuracy->final_drift.norm()
                      << " m with the measured offset " << measured << " s");
  CHECK(on.accuracy->final_drift.norm() < off.accuracy->final_drift.norm());
}
