// The `filter.manifold:` keys of the surface's prior and of the update's
// noise, from the YAML to the manifold updater (docs/config_audit.md; the
// walk, release, reset and global-direction keys have their tests in
// manifold_test.cpp, manifold_adaptive_walk_test.cpp and
// manifold_global_directions_test.cpp).
#include <catch2/catch.hpp>

#include "core/error.h"
#include "core/so3.h"
#include "filter/manifold_updater.h"
#include "filter/state.h"
#include "support/filter_config.h"

using namespace skidvio;
using skidvio::test::filterConfigWith;

namespace {

// The update's Mahalanobis distance for a clone of T_G_O off the prior's
// plane (the robot started level at the origin), with the config's keys.
double mahalanobisOff(std::vector<std::string> overrides, const Pose& T_G_O) {
  // A well-known plane, so that the update's own noise decides.
  for (const char* prior : {"filter.manifold.prior_sigma_curvature=0.001", "filter.manifold.prior_sigma_slope=0.005",
                            "filter.manifold.prior_sigma_offset_m=0.005"})
    overrides.push_back(prior);
  const test::FilterConfig c = filterConfigWith(overrides);
  const Pose& T_I_O = c.base.robot.T_I_O;
  ManifoldUpdater updater(c.filter.manifold);
  const ManifoldPrior prior = updater.initialize(Pose());
  StateInit init;
  init.imu.R_G_I = T_I_O.inverse().R;
  init.imu.p_G_I = T_I_O.inverse().p;
  init.P_imu = Mat15::Identity() * 1e-8;
  init.xi = c.filter.kinematics.xi_prior;
  init.P_xi = Mat5::Identity() * 1e-4;
  init.use_manifold = true;
  init.m = prior.m;
  init.P_m = prior.P_m;
  State state(init);
  ImuState moved = state.imu();
  const Pose T_G_I = T_G_O * T_I_O.inverse();
  moved.R_G_I = T_G_I.R;
  moved.p_G_I = T_G_I.p;
  state.applyImuPropagation(fromSeconds(1.0), moved, Mat15::Identity(), Mat15::Identity() * 1e-8, Vec5::Zero());
  const TimeNs t = state.augmentClone();
  return updater.update(state, t, T_I_O).mahalanobis_sq;
}

}  // namespace

TEST_CASE("filter.manifold.sigma_position_m and sigma_normal_rad: the noise of the height and tilt rows",
          "[config][keys][manifold]") {
  const Pose lifted(Mat3::Identity(), Vec3(1.0, 0.0, 0.06));
  const Pose tilted(Mat3(Exp(Vec3(0.06, 0.0, 0.0))), Vec3(1.0, 0.0, 0.0));
  const std::string loose_height = "filter.manifold.sigma_position_m=0.08", loose_tilt = "filter.manifold.sigma_normal_rad=0.08";
  const double lifted_base = mahalanobisOff({}, lifted), tilted_base = mahalanobisOff({}, tilted);
  REQUIRE(lifted_base > 3.0);
  REQUIRE(tilted_base > 3.0);
  // A looser height row explains a lifted clone, not a tilted one; the tilt row the other way round.
  CHECK(mahalanobisOff({loose_height}, lifted) < 0.2 * lifted_base);
  CHECK(mahalanobisOff({loose_height}, tilted) == Approx(tilted_base).epsilon(0.1));
  CHECK(mahalanobisOff({loose_tilt}, tilted) < 0.2 * tilted_base);
  CHECK(mahalanobisOff({loose_tilt}, lifted) == Approx(lifted_base).epsilon(0.1));
}

TEST_CASE("filter.manifold prior keys: the surface's prior sigmas and its slope", "[config][keys][manifold]") {
  const test::FilterConfig c = filterConfigWith({"filter.manifold.prior_sigma_curvature=0.2",
                                                 "filter.manifold.prior_sigma_slope=0.3",
                                                 "filter.manifold.prior_sigma_offset_m=0.4"});
  const ManifoldPrior prior = manifoldPrior(Pose(), c.filter.manifold);
  CHECK(prior.P_m(ManifoldParam::kA1, ManifoldParam::kA1) == Approx(0.04));
  CHECK(prior.P_m(ManifoldParam::kA3, ManifoldParam::kA3) == Approx(0.04));
  CHECK(prior.P_m(ManifoldParam::kB2, ManifoldParam::kB2) == Approx(0.09));
  CHECK(prior.P_m(ManifoldParam::kC, ManifoldParam::kC) == Approx(0.16));
  // A robot pitched 5 deg nose down at the start: the prior plane slopes with it, or is level.
  const Pose pitched(Mat3(Exp(Vec3(0.0, 5.0 * M_PI / 180.0, 0.0))), Vec3::Zero());
  const Vec6 sloped = manifoldPrior(pitched, filterConfigWith().filter.manifold).m;
  const Vec6 level =
      manifoldPrior(pitched, filterConfigWith({"filter.manifold.prior_slope_from_attitude=false"}).filter.manifold).m;
  CHECK(std::abs(sloped(ManifoldParam::kB1)) == Approx(std::tan(5.0 * M_PI / 180.0)).epsilon(1e-6));
  CHECK(level.norm() == 0.0);
}

TEST_CASE("filter.manifold.reset_after_gated below 0 is a config error naming the key", "[config][keys][manifold]") {
  // It was read without a range: -1 loaded and the estimator threw an internal error at start.
  try {
    filterConfigWith({"filter.manifold.reset_after_gated=-1"});
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK_THAT(e.what(), Catch::Contains("filter.manifold.reset_after_gated") && Catch::Contains("got -1"));
  }
  CHECK(filterConfigWith({"filter.manifold.reset_after_gated=4"}).filter.manifold.reset_after_gated == 4);
}
