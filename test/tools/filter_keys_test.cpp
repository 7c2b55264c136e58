// The `filter:` section's top-level keys, the start's sigmas and the
// degeneracy keys, from the YAML to the estimator's output over the first
// 20 s of `short` (support/key_effect_run.h; docs/config_audit.md).
#include <catch2/catch.hpp>

#include <algorithm>

#include "support/key_effect_run.h"

using namespace skidvio;
using test::KeyEffectRun;
using test::runWithKeys;

namespace {

int mostClones(const KeyEffectRun& r) {
  int n = 0;
  for (const KeyframeEstimate& e : r.estimates) n = std::max(n, e.num_clones);
  return n;
}

long fejResets(const KeyEffectRun& r) {
  long n = 0;
  for (const KeyframeEstimate& e : r.estimates) n += e.msckf.fej_resets;
  return n;
}

long degenerateKeyframes(const KeyEffectRun& r) {
  return std::count_if(r.estimates.begin(), r.estimates.end(), [](const KeyframeEstimate& e) { return e.xi_degenerate; });
}

// Variance of the error-state block at `offset` (ImuErr order) of the first state.
Vec3 startVariance(const std::vector<std::string>& overrides, int offset, double begin_s = 0.0) {
  const std::unique_ptr<Estimator> e = test::startedEstimator(overrides, begin_s);
  REQUIRE(e->initialized());
  return e->state()->covarianceOf({State::imuBlock()}).block<3, 3>(offset, offset).diagonal();
}

}  // namespace

TEST_CASE("filter.mode and track_width_sigma: xi estimated, fixed at the differential drive, or only b",
          "[config][keys][estimator]") {
  const KeyEffectRun xi = runWithKeys({});
  const KeyEffectRun ordinary = runWithKeys({"filter.mode=ordinary"});
  const KeyEffectRun ordinary_b = runWithKeys({"filter.mode=ordinary-b"});
  const Xi b_half = (Xi() << 0.0, 0.188, -0.188, 1.0, 1.0).finished();  // kinematics.track_width 0.376
  CHECK((xi.estimates.back().xi - xi.config.filter.kinematics.xi_prior).norm() > 0.05);
  CHECK((ordinary.estimates.back().xi - b_half).norm() < 1e-9);
  const Xi b = ordinary_b.estimates.back().xi;
  CHECK(std::abs(b(XiIndex::Y_l) - 0.188) > 0.05);  // b moved ...
  CHECK(b(XiIndex::Y_l) == Approx(-b(XiIndex::Y_r)));  // ... and nothing else
  CHECK(std::abs(b(XiIndex::X_v)) < 1e-9);
  CHECK(b(XiIndex::alpha_l) == Approx(1.0).margin(1e-9));

  // ordinary-b starts with sigma(b) = track_width_sigma: Y_l, Y_r = +-b/2 have a quarter of its variance.
  for (const double sigma_b : {0.1, 0.3}) {
    const std::unique_ptr<Estimator> e =
        test::startedEstimator({"filter.mode=ordinary-b", "filter.track_width_sigma=" + std::to_string(sigma_b)});
    const Mat5 P_xi = e->state()->covarianceOf({State::xiBlock()});
    CHECK(P_xi(XiIndex::Y_l, XiIndex::Y_l) == Approx(0.25 * sigma_b * sigma_b).epsilon(1e-6));
  }
}

TEST_CASE("filter.use_camera, use_wheels, use_zupt, manifold.enabled switch their update off", "[config][keys][estimator]") {
  const EstimatorCounters all = runWithKeys({}).counters;
  REQUIRE(all.msckf_features_used > 100);
  REQUIRE(all.odometry_applied > 50);
  REQUIRE(all.zero_velocity_updates > 10);
  REQUIRE(all.manifold_applied > 50);
  const EstimatorCounters no_camera = runWithKeys({"filter.use_camera=false"}).counters;
  CHECK(no_camera.msckf_features_used == 0);
  CHECK(no_camera.wheel_keyframes == no_camera.keyframes);  // keyframes from the wheels' clock
  CHECK(runWithKeys({"filter.use_wheels=false"}).counters.odometry_applied == 0);
  CHECK(runWithKeys({"filter.use_zupt=false"}).counters.zero_velocity_updates == 0);
  CHECK(runWithKeys({"filter.manifold.enabled=false"}).counters.manifold_applied == 0);
}

TEST_CASE("filter.zupt.still_window_s: the still data a zero-velocity update needs", "[config][keys][estimator]") {
  // At rest until 3 s, started at 1 s: a ZUPT each 0.1 s while the last still_window_s were still.
  const long updates = runWithKeys({}).counters.zero_velocity_updates;
  CHECK(updates > 10);
  CHECK(runWithKeys({"filter.zupt.still_window_s=2.5"}).counters.zero_velocity_updates < updates / 2);
}

TEST_CASE("filter.manifold.chi2_multiplier and reanchor_distance_m: the manifold's gate and anchor", "[config][keys][manifold]") {
  const EstimatorCounters base = runWithKeys({}).counters;
  CHECK(base.manifold_gated_out == 0);
  CHECK(runWithKeys({"filter.manifold.chi2_multiplier=0.01"}).counters.manifold_gated_out > base.manifold_applied / 2);
  CHECK(runWithKeys({"filter.manifold.reanchor_distance_m=0.5"}).counters.manifold_reanchors > 3 * base.manifold_reanchors);
}

TEST_CASE("filter.use_fej: first-estimate Jacobians in the MSCKF and the propagation and odometry", "[config][keys][estimator]") {
  // The MSCKF re-linearizes clones only under FEJ (msckf.fej_reset_correction_m 0: all of them).
  CHECK(fejResets(runWithKeys({})) > 1000);
  CHECK(fejResets(runWithKeys({"filter.use_fej=false"})) == 0);
  // Wheel-inertial, without FEJ the odometry update gains yaw information it
  // does not have (docs/odometry_constraint.md): a smaller yaw variance.
  const double yaw_var_fej = runWithKeys({"filter.use_camera=false"}).estimates.back().P_O(2, 2);
  const double yaw_var_current = runWithKeys({"filter.use_camera=false", "filter.use_fej=false"}).estimates.back().P_O(2, 2);
  CHECK(yaw_var_current < 0.95 * yaw_var_fej);
}

TEST_CASE("filter.max_clones is the window length", "[config][keys][estimator]") {
  CHECK(mostClones(runWithKeys({})) == 20);
  CHECK(mostClones(runWithKeys({"filter.max_clones=8"})) == 8);
}

TEST_CASE("filter.init_window_s: the data the start averages", "[config][keys][estimator]") {
  CHECK(test::eventsContaining(runWithKeys({}).events, "initialized at rest from 201 IMU samples") == 1);
  const KeyEffectRun longer = runWithKeys({"filter.init_window_s=2"});
  CHECK(test::eventsContaining(longer.events, "initialized at rest from 401 IMU samples") == 1);
  CHECK(toSeconds(longer.estimates.front().t_ns) > 2.0);
}

TEST_CASE("filter.initialization sigmas are the first state's uncertainty, at rest and in motion", "[config][keys][estimator]") {
  auto sq = [](double s) { return s * s; };
  // At rest (the first 3 s of short): the still sigmas.
  CHECK(startVariance({"filter.initialization.sigma_roll_pitch_rad=0.03"}, ImuErr::kTheta).x() == Approx(sq(0.03)));
  CHECK(startVariance({}, ImuErr::kTheta).x() == Approx(sq(0.01)));
  CHECK(startVariance({"filter.initialization.sigma_velocity_still=0.04"}, ImuErr::kVel).x() == Approx(sq(0.04)));
  CHECK(startVariance({"filter.initialization.sigma_gyro_bias_still=0.004"}, ImuErr::kBg).x() == Approx(sq(0.004)));
  CHECK(startVariance({"filter.initialization.sigma_accel_bias=0.2"}, ImuErr::kBa).x() == Approx(sq(0.2)));
  // The moving sigmas do not apply at rest ...
  CHECK(startVariance({"filter.initialization.sigma_velocity_moving=0.3"}, ImuErr::kVel).x() == Approx(sq(0.01)));
  // ... but in motion (the data from 5 s, on the straight).
  CHECK(startVariance({"filter.initialization.sigma_velocity_moving=0.3"}, ImuErr::kVel, 5.0).x() == Approx(sq(0.3)));
  CHECK(startVariance({"filter.initialization.sigma_gyro_bias_moving=0.01"}, ImuErr::kBg, 5.0).x() == Approx(sq(0.01)));
  CHECK(startVariance({"filter.initialization.sigma_velocity_still=0.04"}, ImuErr::kVel, 5.0).x() == Approx(sq(0.1)));
}

TEST_CASE("filter.camera_timeout_s: frames further apart than it make the keyframes wheel-inertial", "[config][keys][estimator]") {
  const EstimatorCounters frames = runWithKeys({}).counters;
  CHECK(frames.camera_blackouts == 0);
  CHECK(frames.wheel_keyframes == 0);
  const EstimatorCounters impatient = runWithKeys({"filter.camera_timeout_s=0.05"}).counters;  // frames come at 10 Hz
  CHECK(impatient.camera_blackouts > 100);
  CHECK(impatient.wheel_keyframes > 50);
}

TEST_CASE("filter.degeneracy: window and excitation flag degenerate motion, hold_xi stops xi's walk then",
          "[config][keys][observability]") {
  const KeyEffectRun base = runWithKeys({});
  const long flagged = degenerateKeyframes(base);
  CHECK(flagged > 0);
  CHECK(flagged < 20);  // of 95: the straight
  CHECK(degenerateKeyframes(runWithKeys({"filter.degeneracy.window_s=1"})) > 3 * flagged);
  const KeyEffectRun strict = runWithKeys({"filter.degeneracy.min_excitation=1e9"});
  CHECK(degenerateKeyframes(strict) == static_cast<long>(strict.estimates.size()));
  // Every keyframe degenerate: held, xi's variance no longer grows by the walk.
  const KeyEffectRun held = runWithKeys({"filter.degeneracy.min_excitation=1e9", "filter.degeneracy.hold_xi=true"});
  CHECK(held.estimates.back().xi_sigma(XiIndex::X_v) < 0.95 * strict.estimates.back().xi_sigma(XiIndex::X_v));
  CHECK(base.estimates.back().xi_sigma == strict.estimates.back().xi_sigma);  // the flag alone changes nothing
}
