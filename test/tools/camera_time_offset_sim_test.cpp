// The camera-IMU time offset estimated online end to end
// (filter.camera_time_offset, docs/camera_time_offset.md): a simulated
// camera whose clock lags (or leads) the IMU's, not told to the estimator,
// is found to within a few milliseconds and inside its 3 sigma. Over 20
// `short` seeds (31-50) with a 30 ms lag the final estimate was 0.08 ms off
// on average (RMS 0.32 ms, max 0.80 ms, 19 of 20 inside 3 sigma); the
// bounds below are for 30 s runs of seeds not among those.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "core/config_file.h"
#include "support/temp_dir.h"
#include "tools/run/dataset_runner.h"
#include "tools/sim/dataset_export.h"
#include "tools/sim/simulator.h"

using namespace skidvio;

namespace {

struct OffsetRun {
  double t_d_s = 0.0, sigma_s = 0.0;
  long resets = 0;
};

// gyro_factor scales the built-in robot's gyro noise (white and bias walk).
OffsetRun runWithClockOffset(double camera_clock_offset_s, std::uint64_t seed,
                              std::vector<std::string> overrides = {}, double gyro_factor = 1.0) {
  SkidvioConfig robot = loadConfigFile(std::string(SKIDVIO_SOURCE_DIR) + "/config/sim_robot.yaml");
  robot.robot.imu.gyroscope_noise_density *= gyro_factor;
  robot.robot.imu.gyroscope_random_walk *= gyro_factor;
  sim::SimulatorOptions scenario = sim::builtinScenario("short");
  scenario.max_duration_s = 30.0;
  scenario.sensors.camera_clock_offset_s = camera_clock_offset_s;
  const test::TempDir dir;
  const std::filesystem::path dataset = dir.path() / "data";
  sim::writeSimulatedDataset(sim::simulate(robot.robot, scenario, seed), dataset);
  sim::writeSimulationConfig(robot, scenario, seed, dataset);
  overrides.insert(overrides.begin(), "filter.camera_time_offset.estimate=true");
  const RunConfig config = loadRunConfig((dataset / "config.yaml").string(), overrides);
  OffsetRun out;
  RunCallbacks callbacks;
  callbacks.on_keyframe = [&](const KeyframeEstimate& e) {
    out.t_d_s = e.camera_time_offset_s;
    out.sigma_s = e.camera_time_offset_sigma_s;
  };
  out.resets = runDataset(dataset.string(), config, CameraSource::kAuto, callbacks).counters.camera_time_offset_resets;
  return out;
}

}  // namespace

TEST_CASE("a camera clock offset the config does not know is estimated online", "[estimator][camera_time_offset]") {
  for (const double offset_s : {0.025, -0.02}) {
    const OffsetRun r = runWithClockOffset(offset_s, 61);
    WARN("offset " << offset_s << " s: estimated " << r.t_d_s << " +- " << r.sigma_s << " s");
    CHECK(r.resets == 0);
    CHECK(r.sigma_s > 0.0);
    CHECK(r.sigma_s < 0.002);  // from the prior's 10 ms
    CHECK(std::abs(r.t_d_s - offset_s) < 0.003);
    CHECK(std::abs(r.t_d_s - offset_s) < 3.0 * r.sigma_s);
  }
}

TEST_CASE("with a noisy gyro t_d needs the rate window: one reading pulls it towards 0",
          "[estimator][camera_time_offset]") {
  // A 25x gyro: one reading's noise is comparable to the turns' rates, and
  // the straights, where the rate is 0, then say "t_d = 0" (errors in variables).
  for (const std::uint64_t seed : {63u, 64u}) {
    const OffsetRun one = runWithClockOffset(0.03, seed, {"filter.camera_time_offset.rate_window_s=0"}, 25.0);
    const OffsetRun window = runWithClockOffset(0.03, seed, {}, 25.0);
    WARN("seed " << seed << ", 30 ms: one reading " << one.t_d_s << " +- " << one.sigma_s << " s, the window "
                 << window.t_d_s << " +- " << window.sigma_s << " s");
    CHECK(std::abs(window.t_d_s - 0.03) < 3.0 * window.sigma_s + 0.001);
    CHECK(std::abs(window.t_d_s - 0.03) < 0.5 * std::abs(one.t_d_s - 0.03));
  }
}

#ifdef SKIDVIO_HAVE_CERES
TEST_CASE("the BA estimates a camera clock offset the config does not know", "[ba][camera_time_offset]") {
  // The same 30 s run with the BA (t_d a variable of its window,
  // tools/ba/capture_time_reprojection.h); and without the estimate, the
  // 25 ms lag stays unseen (t_d and its sigma 0).
  const OffsetRun r = runWithClockOffset(0.025, 62, {"estimator=ba"});
  WARN("BA: estimated " << r.t_d_s << " +- " << r.sigma_s << " s");
  CHECK(r.sigma_s > 0.0);
  CHECK(r.sigma_s < 0.002);
  CHECK(std::abs(r.t_d_s - 0.025) < 0.003);
  CHECK(std::abs(r.t_d_s - 0.025) < 3.0 * r.sigma_s);
  const OffsetRun off = runWithClockOffset(0.025, 62, {"estimator=ba", "filter.camera_time_offset.estimate=false"});
  CHECK(off.t_d_s == 0.0);
  CHECK(off.sigma_s == 0.0);
}
#endif

#ifdef SKIDVIO_HAVE_CERES
TEST_CASE("the BA with a noisy gyro: its t_d needs the rate window too", "[ba][camera_time_offset]") {
  // The filter's case above, with the BA's capture Jacobian.
  for (const std::uint64_t seed : {63u, 64u}) {
    const OffsetRun one =
        runWithClockOffset(0.03, seed, {"estimator=ba", "filter.camera_time_offset.rate_window_s=0"}, 25.0);
    const OffsetRun window = runWithClockOffset(0.03, seed, {"estimator=ba"}, 25.0);
    WARN("BA, seed " << seed << ", 30 ms: one reading " << one.t_d_s << " +- " << one.sigma_s << " s, the window "
                     << window.t_d_s << " +- " << window.sigma_s << " s");
    CHECK(std::abs(window.t_d_s - 0.03) < 3.0 * window.sigma_s + 0.001);
    CHECK(std::abs(window.t_d_s - 0.03) < 0.5 * std::abs(one.t_d_s - 0.03));
  }
}
#endif

TEST_CASE("a camera time offset beyond max_abs_s is reset, counted and reported", "[estimator][camera_time_offset]") {
  // A 25 ms lag with a 10 ms bound: the estimate crosses it and is put back
  // to 0 (more than once: the lag is real), never left beyond the bound.
  const OffsetRun r = runWithClockOffset(0.025, 61, {"filter.camera_time_offset.max_abs_s=0.01"});
  CHECK(r.resets >= 1);
  CHECK(std::abs(r.t_d_s) <= 0.01);
}
