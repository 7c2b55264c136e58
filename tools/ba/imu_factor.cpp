#include "tools/ba/imu_factor.h"

#include "tools/ba/ba_parameters.h"
#include "tools/ba/factor_jacobians.h"

namespace skidvio::ba {

Vec15 imuResidual(const ImuPreintegration& pre, const ImuState& x_i, const ImuState& x_j, const Vec3& g_G,
                  ImuResidualJacobians* J) {
  const double dt = pre.dt_s;
  const Vec3 db_g = x_i.b_g - pre.b_g_lin, db_a = x_i.b_a - pre.b_a_lin;
  const auto& Jb = pre.d_delta_d_bias;
  const Mat3 J_R_bg = Jb.block<3, 3>(ImuErr::kTheta, 0);
  const Mat3 J_p_bg = Jb.block<3, 3>(ImuErr::kPos, 0), J_p_ba = Jb.block<3, 3>(ImuErr::kPos, 3);
  const Mat3 J_v_bg = Jb.block<3, 3>(ImuErr::kVel, 0), J_v_ba = Jb.block<3, 3>(ImuErr::kVel, 3);

  const Vec3 phi = J_R_bg * db_g;
  const Mat3 dR_c = pre.dR * Exp(phi);
  const Mat3 R_iT = x_i.R_G_I.transpose();
  const Mat3 E = dR_c.transpose() * R_iT * x_j.R_G_I;
  const Vec3 u = x_j.p_G_I - x_i.p_G_I - x_i.v_G_I * dt - 0.5 * g_G * dt * dt;
  const Vec3 w = x_j.v_G_I - x_i.v_G_I - g_G * dt;

  Vec15 r;
  r.segment<3>(ImuErr::kTheta) = Log(E);
  r.segment<3>(ImuErr::kPos) = R_iT * u - (pre.dp + J_p_bg * db_g + J_p_ba * db_a);
  r.segment<3>(ImuErr::kVel) = R_iT * w - (pre.dv + J_v_bg * db_g + J_v_ba * db_a);
  r.segment<3>(ImuErr::kBg) = x_j.b_g - x_i.b_g;
  r.segment<3>(ImuErr::kBa) = x_j.b_a - x_i.b_a;
  if (!J) return r;

  const Mat3 Jr_inv = rightJacobianInverse(r.segment<3>(ImuErr::kTheta));
  const Mat3 I = Mat3::Identity();
  *J = ImuResidualJacobians();
  // Pose tangent columns [dtheta; dp] = kPoseRotOffset, kPosePosOffset.
  J->d_pose_i.block<3, 3>(ImuErr::kTheta, kPoseRotOffset) = -Jr_inv * x_j.R_G_I.transpose() * x_i.R_G_I;
  J->d_pose_i.block<3, 3>(ImuErr::kPos, kPoseRotOffset) = skew(R_iT * u);
  J->d_pose_i.block<3, 3>(ImuErr::kPos, kPosePosOffset) = -R_iT;
  J->d_pose_i.block<3, 3>(ImuErr::kVel, kPoseRotOffset) = skew(R_iT * w);
  J->d_pose_j.block<3, 3>(ImuErr::kTheta, kPoseRotOffset) = Jr_inv;
  J->d_pose_j.block<3, 3>(ImuErr::kPos, kPosePosOffset) = R_iT;

  J->d_speed_bias_i.block<3, 3>(ImuErr::kTheta, SpeedBias::kBg) = -Jr_inv * E.transpose() * rightJacobian(phi) * J_R_bg;
  J->d_speed_bias_i.block<3, 3>(ImuErr::kPos, SpeedBias::kVel) = -R_iT * dt;
  J->d_speed_bias_i.block<3, 3>(ImuErr::kPos, SpeedBias::kBg) = -J_p_bg;
  J->d_speed_bias_i.block<3, 3>(ImuErr::kPos, SpeedBias::kBa) = -J_p_ba;
  J->d_speed_bias_i.block<3, 3>(ImuErr::kVel, SpeedBias::kVel) = -R_iT;
  J->d_speed_bias_i.block<3, 3>(ImuErr::kVel, SpeedBias::kBg) = -J_v_bg;
  J->d_speed_bias_i.block<3, 3>(ImuErr::kVel, SpeedBias::kBa) = -J_v_ba;
  J->d_speed_bias_i.block<3, 3>(ImuErr::kBg, SpeedBias::kBg) = -I;
  J->d_speed_bias_i.block<3, 3>(ImuErr::kBa, SpeedBias::kBa) = -I;
  J->d_speed_bias_j.block<3, 3>(ImuErr::kVel, SpeedBias::kVel) = R_iT;
  J->d_speed_bias_j.block<3, 3>(ImuErr::kBg, SpeedBias::kBg) = I;
  J->d_speed_bias_j.block<3, 3>(ImuErr::kBa, SpeedBias::kBa) = I;
  return r;
}

bool ImuFactor::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const ImuState x_i = imuStateFromParams(parameters[0], parameters[1]);
  const ImuState x_j = imuStateFromParams(parameters[2], parameters[3]);
  ImuResidualJacobians J;
  const Vec15 r = imuResidual(pre_, x_i, x_j, g_G_, jacobians ? &J : nullptr);
  Eigen::Map<Vec15>{residuals} = pre_.sqrt_information * r;
  if (!jacobians) return true;
  const Mat15& S = pre_.sqrt_information;
  setPoseJacobian<15>(jacobians[0], S * J.d_pose_i);
  setJacobian<15, 9>(jacobians[1], S * J.d_speed_bias_i);
  setPoseJacobian<15>(jacobians[2], S * J.d_pose_j);
  setJacobian<15, 9>(jacobians[3], S * J.d_speed_bias_j);
  return true;
}

}  // namespace skidvio::ba
