// The `filter.health:` keys from the YAML to the estimator's counters over
// the first 20 s of `short` (support/key_effect_run.h; docs/config_audit.md).
// The divergence limits are set absurdly tight so that a clean run trips
// them: what each one decides shows in what trips.
#include <catch2/catch.hpp>

#include "support/key_effect_run.h"

using namespace skidvio;
using test::runWithKeys;

TEST_CASE("filter.health.max_gyro_rad_s, max_accel_m_s2, max_wheel_speed_m_s: the physical range", "[config][keys][health]") {
  const EstimatorCounters base = runWithKeys({}).counters;
  CHECK(base.imu_out_of_range == 0);
  CHECK(base.wheel_out_of_range == 0);
  // The first arc turns at 0.6 rad/s; the straight rolls at 0.8 m/s.
  CHECK(runWithKeys({"filter.health.max_gyro_rad_s=0.5"}).counters.imu_out_of_range > 100);
  CHECK(runWithKeys({"filter.health.max_wheel_speed_m_s=0.5"}).counters.wheel_out_of_range > 100);
  // Gravity alone is 9.81 m/s^2 on z: every sample is dropped, the filter never starts.
  const test::KeyEffectRun no_accel = runWithKeys({"filter.health.max_accel_m_s2=9"});
  CHECK(no_accel.counters.imu_out_of_range == no_accel.counters.imu_samples);
  CHECK(no_accel.estimates.empty());
}

TEST_CASE("filter.health divergence speed keys: abs, rel and the keyframes in a row", "[config][keys][health]") {
  const std::string abs = "filter.health.divergence_speed_abs_m_s=1e-4", rel = "filter.health.divergence_speed_rel=1e-4";
  CHECK(runWithKeys({}).counters.divergence_recoveries == 0);
  // The limit is max(abs, rel x wheel speed): both tight, it trips all along ...
  const long both = runWithKeys({abs, rel}).counters.divergence_recoveries;
  CHECK(both > 10);
  // ... the absolute part alone only where the robot is slow ...
  const long abs_only = runWithKeys({abs}).counters.divergence_recoveries;
  CHECK(abs_only < both / 4);
  // ... the relative part alone never (0.5 m/s stands).
  CHECK(runWithKeys({rel}).counters.divergence_recoveries == 0);
  CHECK(runWithKeys({abs, rel, "filter.health.divergence_keyframes=1000"}).counters.divergence_recoveries == 0);
}

TEST_CASE("filter.health.jump_abs_m, jump_rel: how much further than the wheels the estimate may move", "[config][keys][health]") {
  const std::string abs = "filter.health.jump_abs_m=1e-4", rel = "filter.health.jump_rel=0";
  CHECK(runWithKeys({}).counters.estimate_jumps == 0);
  const long both = runWithKeys({abs, rel}).counters.estimate_jumps;
  CHECK(both > 20);
  CHECK(runWithKeys({abs}).counters.estimate_jumps < both / 4);  // rel 1: a wheel distance more
  CHECK(runWithKeys({rel}).counters.estimate_jumps == 0);        // abs 0.5 m
}

TEST_CASE("filter.health.divergence_rejection_streak: rejected intervals in a row that are reported", "[config][keys][health]") {
  const test::KeyEffectRun base = runWithKeys({});
  CHECK(base.counters.rejection_streaks == 0);  // 15
  const test::KeyEffectRun every = runWithKeys({"filter.health.divergence_rejection_streak=1"});
  CHECK(every.counters.rejection_streaks == every.counters.odometry_gated_out);
  CHECK(test::eventsContaining(every.events, "wheels rejected 1 intervals in a row") > 0);
  // (divergence_recovery: test/tools/sensor_faults_sim_test.cpp, "wheels stamped
  // 0.5 s late"; max_gyro_spike_rad_s: test/filter/gyro_spike_test.cpp.)
}
