// The robot and dataset keys whose effect shows in a run: the start's xi
// and pose, the rate check, the time offsets, the timestamp policy, and the
// two keys that must change nothing in a run (docs/config_audit.md; the
// robot keys' effect on the filter pieces: test/filter/robot_keys_test.cpp;
// `estimator`: sensor_pipeline_no_camera_test.cpp).
#include <catch2/catch.hpp>

#include "core/error.h"
#include "support/key_effect_run.h"
#include "support/temp_dir.h"
#include "tools/run/dataset_runner.h"
#include "tools/sim/dataset_export.h"

using namespace skidvio;
using test::KeyEffectRun;
using test::runWithKeys;

namespace {

bool samePoses(const KeyEffectRun& a, const KeyEffectRun& b) {
  if (a.estimates.size() != b.estimates.size()) return false;
  for (std::size_t k = 0; k < a.estimates.size(); ++k) {
    if (a.estimates[k].t_ns != b.estimates[k].t_ns || a.estimates[k].T_G_O.p != b.estimates[k].T_G_O.p) return false;
  }
  return true;
}

}  // namespace

TEST_CASE("kinematics.xi_prior, xi_prior_sigma and track_width are xi's start", "[config][keys][kinematics]") {
  const Xi prior = (Xi() << 0.02, 0.3, -0.25, 0.95, 1.05).finished();
  const std::unique_ptr<Estimator> e = test::startedEstimator(
      {"kinematics.xi_prior=[0.02,0.3,-0.25,0.95,1.05]", "kinematics.xi_prior_sigma=[0.01,0.02,0.03,0.04,0.05]"});
  CHECK((e->state()->xi() - prior).norm() < 1e-15);
  const Vec5 var = e->state()->covarianceOf({State::xiBlock()}).diagonal();
  for (int i = 0; i < 5; ++i) CHECK(var(i) == Approx(0.0001 * (i + 1) * (i + 1)));
  // The ordinary model's xi is the differential drive of track_width.
  const std::unique_ptr<Estimator> ordinary = test::startedEstimator({"filter.mode=ordinary", "kinematics.track_width=0.5"});
  CHECK((ordinary->state()->xi() - (Xi() << 0.0, 0.25, -0.25, 1.0, 1.0).finished()).norm() < 1e-15);
}

TEST_CASE("T_I_O places the IMU over the odometer frame, which starts at the origin", "[config][keys]") {
  // The shipped IMU is 0.05 m ahead of the centre and 0.2 m up; here 0.35 m up.
  const Vec3 p_G_I =
      test::startedEstimator({"T_I_O=[[1,0,0,-0.05],[0,1,0,0],[0,0,1,-0.35],[0,0,0,1]]"})->state()->imu().p_G_I;
  const Vec3 shipped = test::startedEstimator({})->state()->imu().p_G_I;
  CHECK((shipped - Vec3(0.05, 0.0, 0.2)).norm() < 3e-3);  // the start is on a gentle slope
  CHECK((p_G_I - shipped).norm() == Approx(0.15).margin(1e-9));
  CHECK((p_G_I - shipped).z() == Approx(0.15).margin(1e-4));
}

TEST_CASE("imu.rate_hz and wheels.rate_hz: a measured rate far from the configured one is reported", "[config][keys][sampling]") {
  const KeyEffectRun base = runWithKeys({"filter.use_camera=false"});
  CHECK(test::eventsContaining(base.events, "measured rate") == 0);
  const KeyEffectRun imu = runWithKeys({"filter.use_camera=false", "imu.rate_hz=100"});
  CHECK(test::eventsContaining(imu.events, "imu0: measured rate 200 Hz, the config says 100 Hz") == 1);
  const KeyEffectRun wheels = runWithKeys({"filter.use_camera=false", "wheels.rate_hz=50"});
  CHECK(test::eventsContaining(wheels.events, "wheel0: measured rate 100 Hz, the config says 50 Hz") == 1);
  // (Limits from the data, a 30 Hz IMU under a 200 Hz config: test/tools/sensor_rates_sim_test.cpp.)
}

TEST_CASE("kinematics.wheel_radius and camera.rate_hz change nothing in a run", "[config][keys]") {
  // wheel_radius is informational (speeds arrive in m/s); the camera rate is
  // the simulator's and doctor's, the estimator follows the frames' stamps.
  const KeyEffectRun base = runWithKeys({});
  CHECK(samePoses(base, runWithKeys({"kinematics.wheel_radius=0.2"})));
  CHECK(samePoses(base, runWithKeys({"camera.rate_hz=30"})));
}

TEST_CASE("wheels.time_offset_s and camera.time_offset_s re-stamp their streams in the run's queue", "[config][keys][time_offset]") {
  const TimeOrderedQueueOptions o =
      queueOptionsFor(test::simRobotConfig({"wheels.time_offset_s=-0.4", "camera.time_offset_s=0.025"}));
  CHECK(o.wheel_offset_ns == -400'000'000);
  CHECK(o.camera_offset_ns == 25'000'000);
  // What the queue does with them: test/tools/time_ordered_queue_test.cpp; a
  // late wheel stream corrected by its offset gives the clean run: sensor_rates_sim_test.cpp.
}

TEST_CASE("dataset.timestamp_policy: a repeated stamp is dropped and counted, or stops the run", "[config][keys][dataset]") {
  const test::TempDir dir;
  sim::writeSimulatedDataset(test::shortStart(), dir.path());
  std::string imu = dir.read("imu0/data.csv");
  std::size_t row = 0;
  for (int line = 0; line < 100; ++line) row = imu.find('\n', row) + 1;
  imu.insert(row, imu.substr(row, imu.find('\n', row) + 1 - row));  // one IMU row twice
  dir.write("imu0/data.csv", imu);
  sim::writeSimulationConfig(test::simRobotConfig().base, sim::builtinScenario("short"), 1, dir.path());
  const std::string config = (dir.path() / "config.yaml").string();
  const RunSummary dropped = runDataset(dir.path().string(), loadRunConfig(config), CameraSource::kNone, {});
  CHECK(dropped.imu_stats.duplicated == 1);
  CHECK(dropped.counters.keyframes > 50);
  CHECK_THROWS_AS(runDataset(dir.path().string(), loadRunConfig(config, {"dataset.timestamp_policy=error"}),
                             CameraSource::kNone, {}),
                  InputError);
}
