#include "filter/yaw_target_bias.h"

#include "core/so3.h"

namespace skidvio {

Mat65 yawTargetJacobianDerivative(const OdometryIncrement& increment, const Vec2& o, double target_yaw_rad) {
  if (!(increment.t_end_ns > increment.t_begin_ns)) return Mat65::Zero();
  // Small against any interval's yaw noise, large against rounding (the
  // Jacobian is smooth in the yaw: arcs at constant speeds). The yaw-matching
  // offset is linear in the target, so the speeds at target +- kStep are o
  // +- one shift (no second pass over the samples).
  constexpr double kStep = 1e-4;  // rad
  const Vec2 shift = yawMatchingSpeedOffset(increment, target_yaw_rad + kStep) -
                     yawMatchingSpeedOffset(increment, target_yaw_rad);
  return -(constantSpeedIncrement(increment, o + shift).d_pose_d_xi -
           constantSpeedIncrement(increment, o - shift).d_pose_d_xi) /
         (2.0 * kStep);
}

Eigen::Matrix<double, 1, 6> relativeYawRow(const Mat3& R_G_I0, const Mat3& R_G_I1, const Mat3& R_I_O) {
  // R_O0_O1 with the errors: Exp(-R_O_I dtheta_0) R_O0_O1 Exp(R_O_I dtheta_1),
  // so dLog = Jr^-1(phi) R_O_I dtheta_1 - Jl^-1(phi) R_O_I dtheta_0, Jl(phi) = Jr(-phi).
  const Mat3 R_O0_O1 = (R_G_I0 * R_I_O).transpose() * (R_G_I1 * R_I_O);
  const Vec3 phi = Log(R_O0_O1);
  const Mat3 R_O_I = R_I_O.transpose();
  Eigen::Matrix<double, 1, 6> e;
  e.leftCols<3>() = -(rightJacobianInverse(-phi) * R_O_I).row(2);
  e.rightCols<3>() = (rightJacobianInverse(phi) * R_O_I).row(2);
  return e;
}

CommonModeSpeedNoise yawTargetNoise(const State& state, const MatX& H, const std::vector<StateBlock>& blocks,
                                    const Clone& c0, const Clone& c1, const Mat3& R_I_O, const Mat65& G) {
  const Eigen::Matrix<double, 1, 6> e = relativeYawRow(c0.T_G_I.R, c1.T_G_I.R, R_I_O);
  const auto P = state.covariance();
  const int rot0 = c0.offset + kPoseRotOffset, rot1 = c1.offset + kPoseRotOffset;
  CommonModeSpeedNoise out;
  out.d_H_xi_d_c = G;
  // H P e^T, with P e^T read only at the rows of the blocks (no n-vector: no allocation).
  int col = 0;
  for (const StateBlock& b : blocks) {
    for (int i = 0; i < b.size; ++i) {
      const double P_e = P.row(b.offset + i).segment<3>(rot0).dot(e.leftCols<3>()) +
                         P.row(b.offset + i).segment<3>(rot1).dot(e.rightCols<3>());
      out.d_r_d_c += H.col(col + i) * P_e;
    }
    col += b.size;
  }
  out.variance = 1.0;
  return out;
}

}  // namespace skidvio
