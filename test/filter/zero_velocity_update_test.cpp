#include <catch2/catch.hpp>

#include <cmath>

#include "core/so3.h"
#include "filter/zero_velocity_update.h"
#include "support/numerical_jacobian.h"

using namespace skidvio;
using skidvio::test::numericalJacobian;
using skidvio::test::requireJacobianNear;

namespace {

/// Still in truth, but the estimate still believes in 0.6 m/s (a stop right
/// after an IMU gap): the case in which a zero-velocity update could see yaw.
ImuState movingEstimate() {
  ImuState x;
  x.R_G_I = Exp(Vec3(0.05, -0.08, 2.1));
  x.p_G_I = Vec3(12.0, -7.0, 0.4);
  x.v_G_I = Vec3(-0.45, 0.38, 0.02);
  x.b_g = Vec3(1e-3, -2e-3, 5e-4);
  return x;
}

/// The global yaw direction of the IMU error (ImuErr order): rotating the
/// whole trajectory by dpsi about G's z gives dtheta = R^T e3, dp = e3 x p,
/// dv = e3 x v.
Vec15 globalYawDirection(const ImuState& x) {
  Vec15 n = Vec15::Zero();
  n.segment<3>(ImuErr::kTheta) = x.R_G_I.transpose() * Vec3::UnitZ();
  n.segment<3>(ImuErr::kPos) = Vec3::UnitZ().cross(x.p_G_I);
  n.segment<3>(ImuErr::kVel) = Vec3::UnitZ().cross(x.v_G_I);
  return n;
}

StateInit initWithCovariance(const Mat15& P_imu) {
  StateInit init;
  init.imu = movingEstimate();
  init.P_imu = P_imu;
  init.xi = (Vec5() << 0.0, 0.28, -0.28, 1.0, 1.0).finished();
  init.P_xi = Mat5::Identity() * 1e-3;
  return init;
}

}  // namespace

TEST_CASE("zero-velocity residual: H against numerical derivatives", "[zupt]") {
  const ImuState x0 = movingEstimate();
  const Vec3 w_m(0.01, -0.02, 0.005);
  // r = z - h, so dr/d[dtheta; dv; db_g] = -H (at x_fej = x).
  const MatX numeric = numericalJacobian(
      [&](const VecX& d) -> VecX {
        Vec15 delta = Vec15::Zero();
        delta.segment<3>(ImuErr::kTheta) = d.segment<3>(0);
        delta.segment<3>(ImuErr::kVel) = d.segment<3>(3);
        delta.segment<3>(ImuErr::kBg) = d.segment<3>(6);
        const ImuState x = boxplus(x0, delta);
        return -zeroVelocityResidual(x, x, w_m).r;
      },
      9);
  const ZeroVelocityResidual res = zeroVelocityResidual(x0, x0, w_m);
  requireJacobianNear(res.H, numeric, 1e-7, 1e-6, "zero-velocity H");
  // At rest (v = 0) it is the plain [0 I 0]: no rotation column.
  ImuState still = x0;
  still.v_G_I.setZero();
  CHECK(zeroVelocityResidual(still, still, w_m).H.leftCols<3>().cwiseAbs().maxCoeff() == 0.0);
}

TEST_CASE("zero-velocity H at the first estimate annihilates the global yaw direction", "[zupt]") {
  const ImuState x_fej = movingEstimate();
  ImuState x = x_fej;  // the current estimate may differ; H does not use it
  x.v_G_I += Vec3(0.1, -0.2, 0.05);
  const Vec15 n = globalYawDirection(x_fej);
  Eigen::Matrix<double, 9, 1> n_blocks;
  n_blocks << n.segment<3>(ImuErr::kTheta), n.segment<3>(ImuErr::kVel), n.segment<3>(ImuErr::kBg);
  const ZeroVelocityResidual res = zeroVelocityResidual(x, x_fej, Vec3::Zero());
  CHECK((res.H * n_blocks).cwiseAbs().maxCoeff() < 1e-12);
  // v_G_I measured directly (H = [0 I 0], the update before) does not.
  Eigen::Matrix<double, 6, 9> H_global = Eigen::Matrix<double, 6, 9>::Zero();
  H_global.block<3, 3>(0, 3) = Mat3::Identity();
  H_global.block<3, 3>(3, 6) = Mat3::Identity();
  CHECK((H_global * n_blocks).cwiseAbs().maxCoeff() > 0.1);
}

TEST_CASE("zero-velocity update gains no information on the global yaw", "[zupt]") {
  // A covariance that is small everywhere except along the global yaw (57 deg
  // sigma): an unobservable direction the update must leave alone, even though
  // the estimate's velocity is not zero (after an IMU gap it was 0.6 m/s).
  const ImuState x0 = movingEstimate();
  const Vec15 n = globalYawDirection(x0);
  Vec15 sigma_sq = Vec15::Constant(1e-4);
  sigma_sq.segment<3>(ImuErr::kVel).setConstant(1.0);  // the velocity is what it finds out
  const Mat15 P = Mat15(sigma_sq.asDiagonal()) + n * n.transpose();
  State state(initWithCovariance(P));
  const Vec3 yaw_axis_I = x0.R_G_I.transpose() * Vec3::UnitZ();
  const Mat3 P_tt_before = state.covarianceOf({{StateLayout::kImuOffset + ImuErr::kTheta, 3}});
  const double yaw_var_before = yaw_axis_I.dot(P_tt_before * yaw_axis_I);
  REQUIRE(zeroVelocityUpdate(state, x0.b_g, ZeroVelocityOptions()).ok());
  const Mat3 P_tt_after = state.covarianceOf({{StateLayout::kImuOffset + ImuErr::kTheta, 3}});
  const double yaw_var_after = yaw_axis_I.dot(P_tt_after * yaw_axis_I);
  // Measuring v_G_I directly (H = [0 I 0], the update before) took it to 0.74
  // of before: the velocity's part of the yaw direction is 0.59 m/s.
  CHECK(yaw_var_after > 0.99 * yaw_var_before);
  // It still does its job: the velocity is pulled to zero.
  CHECK(state.imu().v_G_I.norm() < 0.1 * x0.v_G_I.norm());
}

TEST_CASE("zero-velocity NIS: r^T (H P H^T + R)^-1 r with the state's whole covariance", "[zupt]") {
  // A covariance with every cross term, so that a block copied from the
  // wrong place changes the result.
  Mat15 A = Mat15::Zero();
  for (int i = 0; i < 15; ++i)
    for (int j = 0; j < 15; ++j) A(i, j) = 0.01 * std::sin(1.0 + 3.0 * i + 7.0 * j);
  const Mat15 P_imu = A * A.transpose() + Mat15::Identity() * 1e-4;
  const State state(initWithCovariance(P_imu));
  const Vec3 w_m(0.004, -0.003, 0.002);
  const ZeroVelocityOptions options;
  const ZeroVelocityResidual res = zeroVelocityResidual(state.imu(), state.imuFej(), w_m);
  MatX H = MatX::Zero(6, state.dim());
  H.middleCols<3>(StateLayout::kImuOffset + ImuErr::kTheta) = res.H.leftCols<3>();
  H.middleCols<3>(StateLayout::kImuOffset + ImuErr::kVel) = res.H.middleCols<3>(3);
  H.middleCols<3>(StateLayout::kImuOffset + ImuErr::kBg) = res.H.rightCols<3>();
  MatX S = H * MatX(state.covariance()) * H.transpose();
  S.diagonal().head<3>().array() += options.sigma_velocity * options.sigma_velocity;
  S.diagonal().tail<3>().array() += options.sigma_gyro * options.sigma_gyro;
  const double reference = res.r.dot(S.ldlt().solve(res.r));
  CHECK(zeroVelocityNis(state, w_m, options) == Approx(reference).epsilon(1e-9));
  // This estimate believes in 0.6 m/s with a velocity sigma of ~0.05 m/s: far beyond the gate.
  CHECK(reference > 38.3);
}
