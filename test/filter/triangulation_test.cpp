#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "filter/triangulation.h"
#include "msckf_test_scene.h"
#include "support/numerical_jacobian.h"

using namespace skidvio;
using skidvio::test::numericalJacobian;
using skidvio::test::requireJacobianNear;

namespace {
constexpr double kFocalPx = 400.0;
constexpr double kSigma1Px = 1.0 / kFocalPx;

std::vector<Vec2> xyOf(const std::vector<CloneObservation>& obs) {
  std::vector<Vec2> xy;
  for (const auto& o : obs) xy.push_back(o.xy);
  return xy;
}
}  // namespace

TEST_CASE("projectInverseDepth Jacobian matches numerical differentiation", "[msckf]") {
  struct Case {
    const char* name;
    Pose T_Ci_A;
    Vec3 abr;
  };
  const std::vector<Case> cases = {
      {"ordinary", Pose(Exp(Vec3(0.1, -0.2, 0.05)), Vec3(0.3, -0.1, 0.2)), Vec3(0.2, -0.1, 0.25)},
      {"straight ahead", Pose(Exp(Vec3(0.0, 0.05, 0.0)), Vec3(-0.4, 0.0, 0.0)), Vec3(0.0, 0.0, 0.5)},
      {"far point", Pose(Exp(Vec3(0.02, 0.3, -0.1)), Vec3(1.0, 0.2, -0.5)), Vec3(-0.3, 0.4, 1e-3)},
      {"anchor itself", Pose(), Vec3(0.1, 0.2, 0.3)},
      {"near-pi about the optical axis", Pose(Exp(Vec3(0.0, 0.0, M_PI - 1e-4)), Vec3(0.2, 0.1, 0.0)),
       Vec3(0.1, -0.2, 0.2)},
  };
  for (const Case& c : cases) {
    SECTION(c.name) {
      Mat23 J;
      const Vec2 xy0 = projectInverseDepth(c.T_Ci_A, c.abr, &J);
      // The value is the projection of p_A_f = [alpha, beta, 1] / rho.
      const Vec3 p_C = c.T_Ci_A * (Vec3(c.abr.x(), c.abr.y(), 1.0) / c.abr.z());
      CHECK((xy0 - p_C.head<2>() / p_C.z()).norm() < 1e-12);
      const MatX J_num = numericalJacobian(
          [&](const VecX& d) -> VecX { return projectInverseDepth(c.T_Ci_A, c.abr + d) - xy0; }, 3, 1e-7);
      requireJacobianNear(J, J_num, 1e-7, 1e-6, c.name);
    }
  }
}

TEST_CASE("triangulation recovers exactly observed points", "[msckf]") {
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> clones(3, 11);
  const Pose T_I_C = test::forwardCameraExtrinsics();
  double worst_linear = 0.0, worst_refined = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    const auto T_G_I = test::cloneWindow(rng, clones(rng), 0.3);
    const Vec3 p_G_f = test::visiblePoint(rng, T_G_I, T_I_C, 1.0, 10.0);
    const auto obs = test::observe(T_G_I, T_I_C, p_G_f);
    const TriangulationOptions options;

    const TriangulationResult linear = triangulateLinear(cameraPoses(obs, T_I_C), xyOf(obs), 0, options);
    REQUIRE(linear.ok());
    worst_linear = std::max(worst_linear, (linear.p_G_f - p_G_f).norm() / p_G_f.norm());

    const TriangulationResult result = triangulateFeature(obs, T_I_C);
    INFO("trial " << trial << ": " << toString(result.status));
    REQUIRE(result.ok());
    worst_refined = std::max(worst_refined, (result.p_G_f - p_G_f).norm() / p_G_f.norm());
    CHECK(result.max_reprojection_error < 1e-10);
    // p_A_f is the same point in the anchor camera.
    CHECK((T_G_I.front() * T_I_C * result.p_A_f - result.p_G_f).norm() < 1e-9);
  }
  CHECK(worst_linear < 1e-8);
  CHECK(worst_refined < 1e-8);
}

TEST_CASE("Gauss-Newton improves on the linear triangulation with 1 px noise", "[msckf]") {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> clones(3, 11);
  const Pose T_I_C = test::forwardCameraExtrinsics();
  const TriangulationOptions options;
  double sum_linear = 0.0, sum_refined = 0.0;
  double sum_cost_linear = 0.0, sum_cost_refined = 0.0;
  int count = 0;
  int refined_better = 0;
  std::vector<double> errors_linear, errors_refined;
  // Depth errors are heavy-tailed at low parallax: enough trials for a stable mean.
  for (int trial = 0; trial < 1000; ++trial) {
    const auto T_G_I = test::cloneWindow(rng, clones(rng), 0.3);
    const Vec3 p_G_f = test::visiblePoint(rng, T_G_I, T_I_C, 1.0, 8.0);
    const auto obs = test::observe(T_G_I, T_I_C, p_G_f, &rng, kSigma1Px);
    const auto T_G_C = cameraPoses(obs, T_I_C);
    const TriangulationResult linear = triangulateLinear(T_G_C, xyOf(obs), 0, options);
    const TriangulationResult refined = triangulateFeature(obs, T_I_C, options);
    // A few noisy low-parallax tracks are rightly rejected; compare the rest.
    if (!linear.ok() || !refined.ok()) continue;
    errors_linear.push_back((linear.p_G_f - p_G_f).norm());
    errors_refined.push_back((refined.p_G_f - p_G_f).norm());
    sum_linear += errors_linear.back();
    sum_refined += errors_refined.back();
    refined_better += errors_refined.back() <= errors_linear.back();
    // The refinement minimizes the reprojection cost: never worse than its start.
    const auto cost = [&](const Vec3& p) {
      double c = 0.0;
      for (std::size_t i = 0; i < obs.size(); ++i) {
        const Vec3 p_C = T_G_C[i].inverse() * p;
        c += (obs[i].xy - p_C.head<2>() / p_C.z()).squaredNorm();
      }
      return c;
    };
    const double cost_linear = cost(linear.p_G_f), cost_refined = cost(refined.p_G_f);
    CHECK(cost_refined <= cost_linear * (1.0 + 1e-12));
    sum_cost_linear += cost_linear;
    sum_cost_refined += cost_refined;
    ++count;
  }
  const double mean_linear = sum_linear / count, mean_refined = sum_refined / count;
  std::sort(errors_linear.begin(), errors_linear.end());
  std::sort(errors_refined.begin(), errors_refined.end());
  const double median_linear = errors_linear[errors_linear.size() / 2];
  const double median_refined = errors_refined[errors_refined.size() / 2];
  INFO("mean error linear " << mean_linear << " m, refined " << mean_refined << " m; median " << median_linear
                            << " / " << median_refined << " m; refined better in " << refined_better << " of "
                            << count);
  CHECK(mean_refined <= mean_linear);
  CHECK(median_refined <= median_linear);
  CHECK(refined_better > count / 2);
  CHECK(count >= 990);
  CHECK(sum_cost_refined < sum_cost_linear);
}

TEST_CASE("the anchor choice does not change the refined point", "[msckf]") {
  std::mt19937 rng(3);
  const Pose T_I_C = test::forwardCameraExtrinsics();
  for (int trial = 0; trial < 20; ++trial) {
    const auto T_G_I = test::cloneWindow(rng, 6, 0.3);
    const Vec3 p_G_f = test::visiblePoint(rng, T_G_I, T_I_C, 1.0, 8.0);
    const auto obs = test::observe(T_G_I, T_I_C, p_G_f, &rng, kSigma1Px);
    const TriangulationResult first = triangulateFeature(obs, T_I_C, TriangulationOptions(), 0);
    const TriangulationResult last = triangulateFeature(obs, T_I_C, TriangulationOptions(), 5);
    REQUIRE(first.ok());
    REQUIRE(last.ok());
    CHECK(last.anchor_index == 5);
    CHECK((first.p_G_f - last.p_G_f).norm() < 1e-7 * p_G_f.norm());
  }
  const auto obs = test::observe(test::cloneWindow(rng, 3, 0.3), T_I_C, Vec3(5.0, 0.0, 0.0));
  CHECK_THROWS_AS(triangulateFeature(obs, T_I_C, TriangulationOptions(), 3), std::invalid_argument);
  CHECK_THROWS_AS(triangulateFeature(obs, T_I_C, TriangulationOptions(), -1), std::invalid_argument);
}

TEST_CASE("degenerate features are rejected with the reason", "[msckf]") {
  std::mt19937 rng(5);
  const Pose T_I_C = test::forwardCameraExtrinsics();
  const auto straightWindow = [](int n, double spacing) {
    std::vector<Pose> T_G_I;
    for (int k = 0; k < n; ++k) T_G_I.emplace_back(Mat3::Identity(), Vec3(spacing * k, 0.0, 0.3));
    return T_G_I;
  };

  SECTION("no view or a single view") {
    const auto T_G_I = straightWindow(1, 0.3);
    const auto obs = test::observe(T_G_I, T_I_C, Vec3(4.0, 0.5, 0.5));
    CHECK(triangulateFeature(obs, T_I_C).status == TriangulationStatus::kTooFewObservations);
    CHECK(triangulateFeature({}, T_I_C).status == TriangulationStatus::kTooFewObservations);
  }
  SECTION("pure rotation, exact and noisy") {
    // The camera rotates about its own centre (the IMU, offset from it, moves).
    std::vector<Pose> T_G_I;
    for (int k = 0; k < 6; ++k) {
      const Pose T_G_C(Exp(Vec3(0.0, 0.0, 0.3 + 0.04 * k)) * T_I_C.R * Exp(Vec3(0.01 * k, -0.02 * k, 0.0)),
                       Vec3(1.0, 2.0, 0.3));
      T_G_I.push_back(T_G_C * T_I_C.inverse());
    }
    const Vec3 p_G_f = test::visiblePoint(rng, T_G_I, T_I_C, 2.0, 6.0, 0.0);
    const auto exact = test::observe(T_G_I, T_I_C, p_G_f);
    const TriangulationResult r_exact = triangulateFeature(exact, T_I_C);
    CHECK(r_exact.status == TriangulationStatus::kIllConditioned);
    CHECK(r_exact.condition_number > 1e10);
    const auto noisy = test::observe(T_G_I, T_I_C, p_G_f, &rng, kSigma1Px);
    CHECK(triangulateFeature(noisy, T_I_C).status == TriangulationStatus::kIllConditioned);
  }
  SECTION("point behind every camera") {
    const auto T_G_I = straightWindow(5, 0.3);
    const auto obs = test::observe(T_G_I, T_I_C, Vec3(-5.0, 0.8, 0.6));  // cameras look along +x
    CHECK(triangulateFeature(obs, T_I_C).status == TriangulationStatus::kBehindCamera);
  }
  SECTION("point passed by the robot: in front of the anchor, behind the last camera") {
    const auto T_G_I = straightWindow(5, 0.3);
    const Vec3 p_G_f(0.8, 1.0, 0.5);  // cameras at x = 0.12 .. 1.32
    const auto obs = test::observe(T_G_I, T_I_C, p_G_f);
    REQUIRE(triangulateLinear(cameraPoses(obs, T_I_C), xyOf(obs), 0, TriangulationOptions()).ok());
    CHECK(triangulateFeature(obs, T_I_C).status == TriangulationStatus::kBehindCamera);
  }
  SECTION("too close and too far") {
    const auto T_G_I = straightWindow(5, 0.3);
    TriangulationOptions options;
    options.max_condition_number = 1e12;  // keep the parallax check out of the way
    // 8 cm ahead of the anchor camera (caught by the linear step) ...
    const auto close = test::observe(straightWindow(3, 0.01), T_I_C, Vec3(0.2, 0.01, 0.33));
    CHECK(triangulateLinear(cameraPoses(close, T_I_C), xyOf(close), 0, options).status ==
          TriangulationStatus::kTooClose);
    CHECK(triangulateFeature(close, T_I_C, options).status == TriangulationStatus::kTooClose);
    // ... or only in the last view (caught by the checks after refinement).
    const auto close_last = test::observe(straightWindow(3, 0.1), T_I_C, Vec3(0.4, 0.3, 0.4));
    REQUIRE(triangulateLinear(cameraPoses(close_last, T_I_C), xyOf(close_last), 0, options).ok());
    CHECK(triangulateFeature(close_last, T_I_C, options).status == TriangulationStatus::kTooClose);
    std::vector<Pose> wide;
    for (int k = 0; k < 5; ++k) wide.emplace_back(Mat3::Identity(), Vec3(0.0, 5.0 * k, 0.3));
    const auto far = test::observe(wide, T_I_C, Vec3(80.0, 10.0, 2.0));
    CHECK(triangulateFeature(far, T_I_C, options).status == TriangulationStatus::kTooFar);
  }
  SECTION("too little baseline for the depth") {
    const auto T_G_I = straightWindow(3, 0.1);  // 0.2 m baseline, point 30 m away
    const auto obs = test::observe(T_G_I, T_I_C, Vec3(30.0, 3.0, 8.0));
    TriangulationOptions options;
    options.max_condition_number = 1e12;
    CHECK(triangulateFeature(obs, T_I_C, options).status == TriangulationStatus::kInsufficientBaseline);
    // The default parallax check already catches it.
    CHECK(triangulateFeature(obs, T_I_C).status == TriangulationStatus::kIllConditioned);
  }
  SECTION("an outlier observation") {
    const auto T_G_I = test::cloneWindow(rng, 6, 0.3);
    auto obs = test::observe(T_G_I, T_I_C, test::visiblePoint(rng, T_G_I, T_I_C, 2.0, 6.0), &rng, kSigma1Px);
    REQUIRE(triangulateFeature(obs, T_I_C).ok());
    obs[3].xy += Vec2(0.15, -0.1);  // ~70 px
    CHECK(triangulateFeature(obs, T_I_C).status == TriangulationStatus::kLargeReprojectionError);
  }
  SECTION("iteration budget exhausted") {
    const auto T_G_I = test::cloneWindow(rng, 6, 0.3);
    const auto obs = test::observe(T_G_I, T_I_C, test::visiblePoint(rng, T_G_I, T_I_C, 2.0, 6.0), &rng, kSigma1Px);
    TriangulationOptions options;
    options.max_iterations = 1;
    CHECK(triangulateFeature(obs, T_I_C, options).status == TriangulationStatus::kNotConverged);
    options.max_iterations = 20;
    const TriangulationResult ok = triangulateFeature(obs, T_I_C, options);
    CHECK(ok.ok());
    CHECK(ok.iterations > 1);
  }
  SECTION("non-finite input") {
    const auto T_G_I = straightWindow(4, 0.3);
    auto obs = test::observe(T_G_I, T_I_C, Vec3(5.0, 0.5, 0.8));
    obs[2].xy.x() = std::numeric_limits<double>::quiet_NaN();
    CHECK(triangulateFeature(obs, T_I_C).status == TriangulationStatus::kNotFinite);
  }
}
