#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "filter/msckf_feature_jacobian.h"
#include "msckf_test_scene.h"
#include "support/numerical_jacobian.h"

using namespace skidvio;
using skidvio::test::numericalJacobian;
using skidvio::test::requireJacobianNear;

namespace {

/// Stacked predictions h(x [+] delta), delta = [clone errors (6 each); dp_G_f].
VecX stackedPrediction(const std::vector<Pose>& T_G_I, const Pose& T_I_C, const Vec3& p_G_f, const VecX& delta) {
  const int n = static_cast<int>(T_G_I.size());
  VecX h(2 * n);
  const Vec3 p = p_G_f + delta.tail<3>();
  for (int k = 0; k < n; ++k) {
    const Pose T = boxplus(T_G_I[static_cast<std::size_t>(k)], delta.segment<6>(6 * k));
    h.segment<2>(2 * k) = projectIntoClone(T, T_I_C, p);
  }
  return h;
}

void checkJacobians(const std::vector<Pose>& T_G_I, const Pose& T_I_C, const Vec3& p_G_f, const std::string& name) {
  const int n = static_cast<int>(T_G_I.size());
  std::mt19937 rng(1);
  std::vector<CloneObservation> obs = test::observe(T_G_I, T_I_C, p_G_f, &rng, 0.003);
  FeatureJacobian J;
  REQUIRE(computeFeatureJacobian(obs, T_I_C, p_G_f, &J));
  REQUIRE(J.r.size() == 2 * n);
  REQUIRE(J.H_x.rows() == 2 * n);  // compact: block k in rows 2k, 2k+1
  const MatX H_x = J.denseHx();
  REQUIRE(H_x.cols() == 6 * n);
  REQUIRE(J.H_f.rows() == 2 * n);
  REQUIRE(J.H_f.cols() == 3);

  const VecX h0 = stackedPrediction(T_G_I, T_I_C, p_G_f, VecX::Zero(6 * n + 3));
  for (int k = 0; k < n; ++k) CHECK((J.r.segment<2>(2 * k) - (obs[k].xy - h0.segment<2>(2 * k))).norm() < 1e-15);

  const MatX numeric = numericalJacobian(
      [&](const VecX& d) -> VecX { return stackedPrediction(T_G_I, T_I_C, p_G_f, d) - h0; }, 6 * n + 3);
  requireJacobianNear(H_x, numeric.leftCols(6 * n), 1e-7, 1e-6, name + ": H_x");
  requireJacobianNear(J.H_f, numeric.rightCols(3), 1e-7, 1e-6, name + ": H_f");
  // Blocks of other clones are exactly zero in the dense form.
  for (int k = 0; k < n; ++k) {
    CHECK(H_x.block(2 * k, 6 * k, 2, 6) == J.H_x.middleRows(2 * k, 2));
    for (int j = 0; j < n; ++j) {
      if (j != k) CHECK(H_x.block(2 * k, 6 * j, 2, 6).cwiseAbs().maxCoeff() == 0.0);
    }
  }
}

}  // namespace

TEST_CASE("feature Jacobians H_x and H_f match numerical differentiation", "[msckf]") {
  const Pose T_I_C = test::forwardCameraExtrinsics();
  SECTION("ordinary random windows") {
    std::mt19937 rng(21);
    for (int trial = 0; trial < 5; ++trial) {
      const auto T_G_I = test::cloneWindow(rng, 3 + 2 * trial, 0.3);
      checkJacobians(T_G_I, T_I_C, test::visiblePoint(rng, T_G_I, T_I_C, 1.0, 10.0), "ordinary");
    }
  }
  SECTION("feature straight ahead of every camera") {
    std::vector<Pose> T_G_I;
    const Vec3 p_G_f(6.0, 0.0, 0.0);
    for (int k = 0; k < 4; ++k) {
      // Place camera k on the x axis looking at the point along its optical axis.
      const Pose T_G_C(T_I_C.R, Vec3(0.5 * k, 0.0, 0.0));
      T_G_I.push_back(T_G_C * T_I_C.inverse());
    }
    for (const Pose& T : T_G_I) CHECK(projectIntoClone(T, T_I_C, p_G_f).norm() < 1e-15);
    checkJacobians(T_G_I, T_I_C, p_G_f, "straight ahead");
  }
  SECTION("near-pi rotations between clones and near-pi attitudes") {
    // Rotations by nearly pi about the optical axis keep the point in view.
    const Vec3 optical_axis_I = T_I_C.R.col(2);
    std::vector<Pose> T_G_I;
    const Mat3 R0 = Exp(Vec3(0.0, 0.0, M_PI - 1e-6));  // facing -x in G
    T_G_I.emplace_back(R0, Vec3(0.0, 0.0, 0.3));
    T_G_I.emplace_back(R0 * Exp(optical_axis_I * (M_PI - 1e-4)), Vec3(-0.3, 0.1, 0.3));
    T_G_I.emplace_back(R0 * Exp(optical_axis_I * -(M_PI - 1e-7)), Vec3(-0.6, -0.1, 0.32));
    T_G_I.emplace_back(Exp(Vec3(0.01, -0.02, 1.0).normalized() * (M_PI - 1e-5)), Vec3(-0.9, 0.0, 0.3));
    const Vec3 p_G_f(-5.0, 0.4, 0.8);
    for (const Pose& T : T_G_I) {
      double depth = 0.0;
      projectIntoClone(T, T_I_C, p_G_f, nullptr, nullptr, &depth);
      REQUIRE(depth > 0.0);
    }
    checkJacobians(T_G_I, T_I_C, p_G_f, "near pi");
  }
}

TEST_CASE("feature Jacobians use first-estimate poses when given", "[msckf]") {
  std::mt19937 rng(31);
  const Pose T_I_C = test::forwardCameraExtrinsics();
  const auto T_G_I = test::cloneWindow(rng, 5, 0.3);
  const Vec3 p_G_f = test::visiblePoint(rng, T_G_I, T_I_C, 2.0, 8.0);
  const auto obs = test::observe(T_G_I, T_I_C, p_G_f, &rng, 0.003);
  // First estimates: the same clones a little off.
  std::vector<Pose> T_G_I_fej;
  std::normal_distribution<double> n(0.0, 0.02);
  for (const Pose& T : T_G_I) T_G_I_fej.push_back(boxplus(T, Vec6(n(rng), n(rng), n(rng), n(rng), n(rng), n(rng))));

  FeatureJacobian current, fej, at_fej;
  REQUIRE(computeFeatureJacobian(obs, T_I_C, p_G_f, &current));
  REQUIRE(computeFeatureJacobian(obs, T_I_C, p_G_f, &fej, &T_G_I_fej));
  std::vector<CloneObservation> obs_at_fej = obs;
  for (std::size_t k = 0; k < obs.size(); ++k) obs_at_fej[k].T_G_I = T_G_I_fej[k];
  REQUIRE(computeFeatureJacobian(obs_at_fej, T_I_C, p_G_f, &at_fej));

  CHECK((fej.r - current.r).norm() == 0.0);      // residual from the current estimate
  CHECK((fej.H_x - at_fej.H_x).norm() == 0.0);   // Jacobians from the first estimates
  CHECK((fej.H_f - at_fej.H_f).norm() == 0.0);
  CHECK((fej.H_x - current.H_x).norm() > 1e-3);  // and they do differ
  std::vector<Pose> wrong_size(T_G_I_fej.begin(), T_G_I_fej.end() - 1);
  CHECK_THROWS_AS(computeFeatureJacobian(obs, T_I_C, p_G_f, &fej, &wrong_size), std::invalid_argument);
}

TEST_CASE("feature Jacobian refuses a point behind a camera", "[msckf]") {
  const Pose T_I_C = test::forwardCameraExtrinsics();
  std::vector<CloneObservation> obs = {{Pose(), Vec2(0.1, 0.0)}, {Pose(Mat3::Identity(), Vec3(3.0, 0.0, 0.0)), Vec2(0.0, 0.0)}};
  FeatureJacobian J;
  J.r = VecX::Constant(1, 42.0);
  CHECK_FALSE(computeFeatureJacobian(obs, T_I_C, Vec3(2.0, 0.5, 0.0), &J));  // behind the second camera
  CHECK(J.r.size() == 1);  // untouched
  CHECK(computeFeatureJacobian(obs, T_I_C, Vec3(5.0, 0.5, 0.0), &J));
  CHECK_THROWS_AS(computeFeatureJacobian({}, T_I_C, Vec3(5.0, 0.5, 0.0), &J), std::invalid_argument);
  const std::vector<CloneObservation> too_many(kMaxFeatureObservations + 1, obs[0]);
  CHECK_THROWS_AS(computeFeatureJacobian(too_many, T_I_C, Vec3(5.0, 0.5, 0.0), &J), std::invalid_argument);
}
