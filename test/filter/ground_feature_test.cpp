#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "filter/ground_feature.h"
#include "filter/msckf_feature_jacobian.h"
#include "msckf_test_scene.h"
#include "support/numerical_jacobian.h"

using namespace skidvio;
using skidvio::test::numericalJacobian;
using skidvio::test::requireJacobianNear;

namespace {

/// The simulator robot's odometer frame: 0.05 m behind and 0.20 m below the
/// IMU, here also tilted a little so that R_I_O is not the identity.
Pose odometerExtrinsics() { return Pose(Exp(Vec3(0.02, -0.03, 0.01)), Vec3(-0.05, 0.01, -0.20)); }

/// A point at height h above the ground plane of the clone T_G_I, at
/// (x, y) in its odometer frame.
Vec3 pointAboveGround(const Pose& T_G_I, const Pose& T_I_O, double x, double y, double h) {
  return (T_G_I * T_I_O) * Vec3(x, y, h);
}

/// A window of `clones` clones 0.4 m apart seen with the tilted odometer
/// frame and a forward camera, the default ground options, 1/400 bearings.
struct GroundScene {
  GroundScene(std::mt19937& rng, int clones) : T_G_I(test::cloneWindow(rng, clones, 0.4)) {}
  Pose T_I_O = odometerExtrinsics();
  Pose T_I_C = test::forwardCameraExtrinsics();
  std::vector<Pose> T_G_I;
  GroundFeatureOptions options;
  double sigma_bearing = 1.0 / 400.0;
};

}  // namespace

TEST_CASE("ground height: the value and its Jacobians against central differences", "[msckf][ground]") {
  std::mt19937 rng(91);
  const Pose T_I_O = odometerExtrinsics();
  for (const Pose& T_G_I : test::cloneWindow(rng, 4, 0.5)) {
    const Vec3 p_G_f = pointAboveGround(T_G_I, T_I_O, 3.0, -1.5, 0.25);
    Mat16 H_x;
    Mat13 H_f;
    double horizontal = 0.0;
    CHECK(groundHeight(T_G_I, T_I_O, p_G_f, &H_x, &H_f, &horizontal) == Approx(0.25).margin(1e-12));
    CHECK(horizontal == Approx(std::hypot(3.0, -1.5)).epsilon(1e-12));
    const double h0 = groundHeight(T_G_I, T_I_O, p_G_f);
    const MatX numeric = numericalJacobian(
        [&](const VecX& d) -> VecX {
          VecX out(1);
          out(0) = groundHeight(boxplus(T_G_I, Vec6(d.head<6>())), T_I_O, p_G_f + d.tail<3>()) - h0;
          return out;
        },
        9);
    requireJacobianNear(H_x, numeric.leftCols(6), 1e-8, 1e-7, "d h / d clone");
    requireJacobianNear(H_f, numeric.rightCols(3), 1e-8, 1e-7, "d h / d p_G_f");
  }
}

TEST_CASE("ground height: a point on the plane is at 0, whatever the robot's pose", "[msckf][ground]") {
  const Pose T_I_O = odometerExtrinsics();
  const Pose T_G_I(Exp(Vec3(0.1, -0.08, 2.0)), Vec3(5.0, -3.0, 1.2));
  CHECK(std::abs(groundHeight(T_G_I, T_I_O, pointAboveGround(T_G_I, T_I_O, -4.0, 7.0, 0.0))) < 1e-12);
  // Invariant to moving robot and point together.
  const Pose T_G_G2(Exp(Vec3(0.3, 0.2, -1.0)), Vec3(10.0, 2.0, -3.0));
  const Vec3 p_G_f = pointAboveGround(T_G_I, T_I_O, 2.0, 1.0, -0.1);
  CHECK(groundHeight(T_G_G2 * T_G_I, T_I_O, T_G_G2 * p_G_f) == Approx(-0.1).margin(1e-12));
}

TEST_CASE("ground row: classification, the nearest clone, the noise and the whitening", "[msckf][ground]") {
  std::mt19937 rng(92);
  const GroundScene s(rng, 5);

  // 1.5 m ahead of the last clone, 2 cm low: a ground point, nearest to the last clone.
  const Vec3 p_ground = pointAboveGround(s.T_G_I.back(), s.T_I_O, 1.5, 0.3, -0.02);
  const auto obs = test::observe(s.T_G_I, s.T_I_C, p_ground);
  GroundRow row;
  REQUIRE(groundRow(obs, nullptr, s.T_I_O, 0.0, p_ground, s.options, s.sigma_bearing, &row));
  CHECK(row.observation == 4);
  CHECK(row.height_m == Approx(-0.02).margin(1e-12));
  const double d = std::hypot(1.5, 0.3);
  const double sigma = std::sqrt(std::pow(s.options.sigma_m, 2) + std::pow(s.options.sigma_slope * d, 2) +
                                 std::pow(0.5 * s.options.sigma_curvature * d * d, 2));
  CHECK(row.sigma_m == Approx(sigma).epsilon(1e-12));
  CHECK(groundHeightSigma(s.options, d) == Approx(sigma).epsilon(1e-12));
  const double weight = s.sigma_bearing / sigma;
  CHECK(row.r == Approx(weight * 0.02).epsilon(1e-12));
  Mat16 H_x;
  Mat13 H_f;
  groundHeight(s.T_G_I.back(), s.T_I_O, p_ground, &H_x, &H_f);
  CHECK((row.H_x - weight * H_x).cwiseAbs().maxCoeff() < 1e-15);
  CHECK((row.H_f - weight * H_f).cwiseAbs().maxCoeff() < 1e-15);

  // The Jacobians at other poses (first estimates) when given, the residual not.
  std::vector<Pose> fej = s.T_G_I;
  fej.back() = boxplus(fej.back(), (Vec6() << 0.01, -0.02, 0.0, 0.03, 0.0, -0.01).finished());
  GroundRow row_fej;
  REQUIRE(groundRow(obs, &fej, s.T_I_O, 0.0, p_ground, s.options, s.sigma_bearing, &row_fej));
  CHECK(row_fej.r == row.r);
  groundHeight(fej.back(), s.T_I_O, p_ground, &H_x, &H_f);
  CHECK((row_fej.H_x - weight * H_x).cwiseAbs().maxCoeff() < 1e-15);
  CHECK((row_fej.H_x - row.H_x).cwiseAbs().maxCoeff() > 1e-6);

  // Not a ground point: too high, too low, too far.
  GroundRow untouched;
  untouched.observation = 99;
  for (const Vec3& p : {pointAboveGround(s.T_G_I.back(), s.T_I_O, 1.5, 0.3, 0.15),
                        pointAboveGround(s.T_G_I.back(), s.T_I_O, 1.5, 0.3, -0.15),
                        pointAboveGround(s.T_G_I.back(), s.T_I_O, 20.0, 0.0, 0.0)}) {
    CHECK_FALSE(groundRow(test::observe(s.T_G_I, s.T_I_C, p), nullptr, s.T_I_O, 0.0, p, s.options, s.sigma_bearing,
                          &untouched));
    CHECK(untouched.observation == 99);
  }
  const std::vector<Pose> too_few(2, Pose());
  CHECK_THROWS_AS(groundRow(obs, &too_few, s.T_I_O, 0.0, p_ground, s.options, s.sigma_bearing, &row),
                  std::invalid_argument);
}

TEST_CASE("a ground row appended to a feature and removed again", "[msckf][ground]") {
  std::mt19937 rng(93);
  const Pose T_I_C = test::forwardCameraExtrinsics();
  const auto T_G_I = test::cloneWindow(rng, 3, 0.4);
  const Vec3 p_G_f = test::visiblePoint(rng, T_G_I, T_I_C, 2.0, 6.0);
  FeatureJacobian fj;
  REQUIRE(computeFeatureJacobian(test::observe(T_G_I, T_I_C, p_G_f), T_I_C, p_G_f, &fj));
  const FeatureJacobian plain = fj;
  GroundRow row;
  row.observation = 1;
  row.r = 0.3;
  row.H_x << 1, 2, 3, 4, 5, 6;
  row.H_f << 7, 8, 9;
  row.H_offset = -0.4;
  appendGroundRow(row, &fj);
  REQUIRE(fj.r.size() == 7);
  CHECK(fj.ground_H_offset == -0.4);
  CHECK(fj.hasGroundRow());
  CHECK(fj.observations() == 3);
  CHECK(fj.r(6) == 0.3);
  CHECK(fj.H_f.row(6) == row.H_f);
  const MatX H = fj.denseHx();
  REQUIRE(H.rows() == 7);
  CHECK(H.block<1, 6>(6, 6) == row.H_x);
  CHECK(H.block<1, 6>(6, 0).cwiseAbs().maxCoeff() == 0.0);
  CHECK(H.block<1, 6>(6, 12).cwiseAbs().maxCoeff() == 0.0);
  CHECK_THROWS_AS(appendGroundRow(row, &fj), std::invalid_argument);  // one only
  removeGroundRow(&fj);
  CHECK_FALSE(fj.hasGroundRow());
  CHECK(fj.ground_H_offset == 0.0);
  CHECK(fj.r == plain.r);
  CHECK(fj.H_f == plain.H_f);
  row.observation = 3;  // out of range
  CHECK_THROWS_AS(appendGroundRow(row, &fj), std::invalid_argument);
}

TEST_CASE("ground row with the ground offset: the shifted plane, its classification and its Jacobian", "[msckf][ground]") {
  std::mt19937 rng(94);
  const GroundScene s(rng, 4);
  // 5 cm under O's plane: a ground point of the plane at -0.04, not of the one at +0.04.
  const Vec3 p = pointAboveGround(s.T_G_I.back(), s.T_I_O, 2.0, -0.5, -0.05);
  const auto obs = test::observe(s.T_G_I, s.T_I_C, p);
  GroundRow row;
  REQUIRE(groundRow(obs, nullptr, s.T_I_O, -0.04, p, s.options, s.sigma_bearing, &row));
  CHECK(row.height_m == Approx(-0.05).margin(1e-12));
  const double weight = s.sigma_bearing / row.sigma_m;
  CHECK(row.r == Approx(weight * 0.01).epsilon(1e-10));
  CHECK_FALSE(groundRow(obs, nullptr, s.T_I_O, 0.04, p, s.options, s.sigma_bearing, &row));

  // d r / d z_O_ground = -H_offset (r = 0 - h(x, z)), against central differences.
  REQUIRE(groundRow(obs, nullptr, s.T_I_O, -0.04, p, s.options, s.sigma_bearing, &row));
  const auto residual = [&](const VecX& dz) {
    GroundRow moved;
    REQUIRE(groundRow(obs, nullptr, s.T_I_O, -0.04 + dz(0), p, s.options, s.sigma_bearing, &moved));
    return VecX::Constant(1, moved.r);
  };
  const MatX numerical = numericalJacobian(residual, 1, 1e-6);
  requireJacobianNear(MatX::Constant(1, 1, -row.H_offset), numerical, 1e-9);
  CHECK(row.H_offset == Approx(-weight).epsilon(1e-12));
}
