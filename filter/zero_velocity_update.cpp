#include "filter/zero_velocity_update.h"

#include <Eigen/Cholesky>

#include "core/so3.h"

namespace skidvio {

ZeroVelocityResidual zeroVelocityResidual(const ImuState& x, const ImuState& x_fej, const Vec3& mean_w_m) {
  // The velocity is measured in I, not as v_G_I = 0: with R = R_hat Exp(dtheta),
  // dh = [R^T v]x dtheta + R^T dv, and at the first estimate this H annihilates
  // the global yaw direction (dtheta = R^T e3, dv = e3 x v), which H = [0 I 0]
  // does not when v_hat != 0. After an IMU gap the first still update then
  // took the yaw sigma from 2.7 to 0.2 deg, a yaw no still update can see.
  ZeroVelocityResidual res;
  res.r << -x.R_G_I.transpose() * x.v_G_I, mean_w_m - x.b_g;
  res.H.block<3, 3>(0, 0) = skew(x_fej.R_G_I.transpose() * x_fej.v_G_I);
  res.H.block<3, 3>(0, 3) = x_fej.R_G_I.transpose();
  res.H.block<3, 3>(3, 6) = Mat3::Identity();
  return res;
}

namespace {

// Fixed sizes and a constant block list: no heap at a still keyframe (issue 21).
const std::vector<StateBlock>& zeroVelocityBlocks() {
  static const std::vector<StateBlock> kBlocks = {{StateLayout::kImuOffset + ImuErr::kTheta, 3},
                                                  {StateLayout::kImuOffset + ImuErr::kVel, 3},
                                                  {StateLayout::kImuOffset + ImuErr::kBg, 3}};
  return kBlocks;
}

Mat6 zeroVelocityNoise(const ZeroVelocityOptions& options) {
  Mat6 R = Mat6::Zero();
  R.diagonal() << Vec3::Constant(options.sigma_velocity * options.sigma_velocity),
      Vec3::Constant(options.sigma_gyro * options.sigma_gyro);
  return R;
}

}  // namespace

double zeroVelocityNis(const State& state, const Vec3& mean_w_m, const ZeroVelocityOptions& options) {
  const ZeroVelocityResidual res = zeroVelocityResidual(state.imu(), state.imuFej(), mean_w_m);
  // The 9x9 covariance of [dtheta; dv; db_g] from P's blocks, in fixed sizes.
  const auto P = state.covariance();
  const std::vector<StateBlock>& blocks = zeroVelocityBlocks();
  Eigen::Matrix<double, 9, 9> P_x;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) P_x.block<3, 3>(3 * i, 3 * j) = P.block<3, 3>(blocks[i].offset, blocks[j].offset);
  const Mat6 S = res.H * P_x * res.H.transpose() + zeroVelocityNoise(options);
  return res.r.dot(S.ldlt().solve(res.r));
}

UpdateResult zeroVelocityUpdate(State& state, const Vec3& mean_w_m, const ZeroVelocityOptions& options) {
  const ZeroVelocityResidual res = zeroVelocityResidual(state.imu(), state.imuFej(), mean_w_m);
  return state.update(res.H, zeroVelocityBlocks(), res.r, zeroVelocityNoise(options));
}

}  // namespace skidvio
