#include <catch2/catch.hpp>

#include <random>

#include "core/so3.h"
#include "filter/odometry_residual.h"
#include "filter/yaw_target_bias.h"
#include "support/numerical_jacobian.h"

using namespace skidvio;

namespace {

const Xi kXi = (Xi() << 0.01, 0.29, -0.31, 0.95, 0.93).finished();

// Exact wheel samples at 100 Hz on a gentle left arc, one 0.2 s interval: the
// paper-loop curve where a noisy gyro's yaw over an interval is as large as
// the yaw itself.
std::vector<WheelSample> arcSamples(const Vec2& o) {
  std::vector<WheelSample> out;
  for (int i = 0; i < 60; ++i) out.push_back({fromSeconds(i / 100.0), o(0), o(1)});
  return out;
}

}  // namespace

TEST_CASE("yaw target: the relative yaw's row against numerical differentiation", "[odometry]") {
  const Mat3 R_G_I0 = Exp(Vec3(0.1, -0.2, 1.3));
  const Mat3 R_G_I1 = R_G_I0 * Exp(Vec3(0.02, 0.03, 0.25));
  const Mat3 R_I_O = Exp(Vec3(0.05, 0.1, -1.5));  // not axis-aligned
  const auto yaw = [&](const Mat3& R0, const Mat3& R1) { return Log((R0 * R_I_O).transpose() * (R1 * R_I_O))(2); };
  const MatX numeric = test::numericalJacobian(
      [&](const VecX& d) {
        return VecX::Constant(1, yaw(R_G_I0 * Exp(d.head<3>()), R_G_I1 * Exp(d.tail<3>())) - yaw(R_G_I0, R_G_I1));
      },
      6);
  test::requireJacobianNear(relativeYawRow(R_G_I0, R_G_I1, R_I_O), numeric, 1e-8, 1e-7, "d yaw / d [dtheta_0, dtheta_1]");
}

TEST_CASE("yaw target: the correction cancels the update's Monte-Carlo bias on xi", "[odometry]") {
  // Exact wheels; the second clone's yaw has an error eps ~ N(0, sigma^2)
  // (a noisy gyro). The update of xi alone, dx = -P H_xi^T S^-1 r with P and S
  // fixed, over antithetic pairs (eps, -eps): what is linear in eps cancels,
  // the mean is the second-order bias. The Jacobian's share of it (the mean
  // less that of the same update with the noise-free Jacobian) is what the
  // correction P G^T S^-1 g sigma^2 models, g = d r / d eps.
  const Vec2 o(1.18, 1.24);
  const auto samples = arcSamples(o);
  OdometryNoise noise;
  noise.speed_density = 1e-4;
  const OdometryIncrement inc = preintegrateWheels(samples, fromSeconds(0.1), fromSeconds(0.3), kXi, noise);
  const Pose T_I_O = Pose::Identity();
  const Pose T_G_I0 = Pose::Identity();
  const Pose T_G_I1 = inc.T_Ob_Oe;  // the true motion
  const double sigma = 2e-3;        // rad over the interval: a gyro 25x the simulator's
  Mat5 P = Vec5(0.05, 0.1, 0.1, 0.02, 0.02).cwiseAbs2().asDiagonal();
  const auto residual_at = [&](double eps, double target_yaw) {
    OdometryIncrement i = inc;
    i.d_pose_d_xi = denoisedXiJacobian(samples, i, target_yaw);
    const Pose T1(T_G_I1.R * Exp(Vec3(0.0, 0.0, eps)), T_G_I1.p);
    return odometryResidual(T_G_I0, T1, T_I_O, i, kXi);
  };
  const OdometryResidual clean = residual_at(0.0, inc.yaw_rad);
  const Mat6 S = clean.H_xi * P * clean.H_xi.transpose() + inc.covariance + Mat6::Identity() * 1e-6;
  const Mat6 S_inv = S.inverse();
  // g = d r / d eps by central differences (the residual's yaw row, mostly).
  const Vec6 g = (residual_at(1e-6, inc.yaw_rad).r - residual_at(-1e-6, inc.yaw_rad).r) / 2e-6;
  CommonModeSpeedNoise yaw_noise;
  yaw_noise.d_H_xi_d_c = yawTargetJacobianDerivative(inc, denoisedSpeeds(samples, inc, inc.yaw_rad), inc.yaw_rad);
  yaw_noise.d_r_d_c = g;
  yaw_noise.variance = sigma * sigma;
  const Vec5 correction = commonModeBiasCorrection(P, S, yaw_noise);

  std::mt19937 rng(5);
  std::normal_distribution<double> normal(0.0, sigma);
  Vec5 mean_dx = Vec5::Zero(), mean_dx_oracle = Vec5::Zero();
  const int pairs = 2000;
  for (int k = 0; k < pairs; ++k) {
    const double eps = normal(rng);
    for (const double e : {eps, -eps}) {
      const OdometryResidual res = residual_at(e, inc.yaw_rad + e);  // the target is the noisy clones' yaw
      mean_dx += -P * res.H_xi.transpose() * S_inv * res.r / (2.0 * pairs);
      mean_dx_oracle += -P * clean.H_xi.transpose() * S_inv * res.r / (2.0 * pairs);
    }
  }
  const Vec5 jacobian_bias = mean_dx - mean_dx_oracle;
  INFO("mean dx " << mean_dx.transpose() << "\njacobian's share " << jacobian_bias.transpose() << "\ncorrection "
                  << correction.transpose());
  // The noisy target shrinks the ICR positions (Y_l down, Y_r up), and the correction cancels that.
  CHECK(jacobian_bias(XiIndex::Y_l) < 0.0);
  CHECK(jacobian_bias(XiIndex::Y_r) > 0.0);
  for (int i = 0; i < 5; ++i)
    CHECK(std::abs(correction(i) + jacobian_bias(i)) < 0.05 * jacobian_bias.cwiseAbs().maxCoeff());
}

TEST_CASE("yaw target: the residual's covariance with the yaw error is H P e^T", "[odometry]") {
  // Two clones with correlated covariance; g from yawTargetNoise against the dense product.
  StateInit init;
  init.P_imu = Mat15::Identity() * 1e-3;
  init.P_xi = Mat5::Identity() * 1e-3;
  State s(init);
  s.augmentClone();
  std::mt19937 rng(9);
  std::normal_distribution<double> normal(0.0, 1.0);
  Mat15 Phi = Mat15::Identity();
  for (int i = 0; i < 15; ++i)
    for (int j = 0; j < 15; ++j) Phi(i, j) += 0.1 * normal(rng);
  ImuState x = s.imu();
  x.R_G_I = Exp(Vec3(0.01, -0.02, 0.2));
  x.p_G_I = Vec3(0.3, 0.05, 0.0);
  s.applyImuPropagation(fromSeconds(0.2), x, Phi, Mat15::Identity() * 1e-4, Vec5::Constant(1e-6));
  s.augmentClone();
  const Clone& c0 = s.clones().begin()->second;
  const Clone& c1 = s.clones().rbegin()->second;
  const std::vector<StateBlock> blocks = {c0.block(), c1.block(), State::xiBlock()};
  MatX H(6, 17);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 17; ++j) H(i, j) = normal(rng);
  const Mat3 R_I_O = Exp(Vec3(0.0, 0.1, 0.3));
  const Mat65 G = Mat65::Constant(0.5);
  const CommonModeSpeedNoise noise = yawTargetNoise(s, H, blocks, c0, c1, R_I_O, G);
  // Dense: e over the stacked blocks (rotations first in each clone), P of the stacked blocks.
  VecX e = VecX::Zero(17);
  const Eigen::Matrix<double, 1, 6> row = relativeYawRow(c0.T_G_I.R, c1.T_G_I.R, R_I_O);
  e.segment<3>(0) = row.leftCols<3>().transpose();
  e.segment<3>(6) = row.rightCols<3>().transpose();
  const Vec6 expected = H * s.covarianceOf(blocks) * e;
  CHECK((noise.d_r_d_c - expected).cwiseAbs().maxCoeff() < 1e-12 * expected.cwiseAbs().maxCoeff());
  CHECK(noise.d_H_xi_d_c == G);
  CHECK(noise.variance == 1.0);
}
