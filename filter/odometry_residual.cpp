#include "filter/odometry_residual.h"

namespace skidvio {

OdometryResidual odometryResidual(const Pose& T_G_I0, const Pose& T_G_I1, const Pose& T_I_O,
                                  const OdometryIncrement& inc, const Xi& xi, bool with_jacobians) {
  const Pose T_G_O0 = T_G_I0 * T_I_O;
  const Pose T_G_O1 = T_G_I1 * T_I_O;
  const Mat3 dR_h = T_G_O0.R.transpose() * T_G_O1.R;
  const Vec3 dp_h = T_G_O0.R.transpose() * (T_G_O1.p - T_G_O0.p);

  // The increment moved from xi_lin to xi to first order.
  const Vec5 dxi = xi - inc.xi_lin;
  const Eigen::Matrix<double, 3, 5> J_theta = inc.d_pose_d_xi.middleRows<3>(kPoseRotOffset);
  const Eigen::Matrix<double, 3, 5> J_p = inc.d_pose_d_xi.middleRows<3>(kPosePosOffset);
  const Mat3 dR_pred = inc.T_Ob_Oe.R * Exp(J_theta * dxi);
  const Vec3 dp_pred = inc.T_Ob_Oe.p + J_p * dxi;

  const Mat3 E = dR_pred.transpose() * dR_h;
  OdometryResidual out;
  const Vec3 r_theta = Log(E);
  out.r.segment<3>(kPoseRotOffset) = r_theta;
  out.r.segment<3>(kPosePosOffset) = dp_h - dp_pred;
  if (!with_jacobians) return out;

  const Mat3 R_O_I = T_I_O.R.transpose();
  const Mat3 Jr_inv = rightJacobianInverse(r_theta);
  constexpr int rot = kPoseRotOffset, pos = kPosePosOffset;

  // Clone 0: R_G_O0 -> R_G_O0 Exp(R_O_I dtheta0); p_G_O0 -> p_G_O0 + dp0 - R_G_I0 [p_I_O]x dtheta0.
  out.H_clone0.block<3, 3>(rot, rot) = -Jr_inv * dR_h.transpose() * R_O_I;
  out.H_clone0.block<3, 3>(pos, rot) = skew(dp_h) * R_O_I + R_O_I * skew(T_I_O.p);
  out.H_clone0.block<3, 3>(pos, pos) = -T_G_O0.R.transpose();
  // Clone 1: R_G_O1 -> R_G_O1 Exp(R_O_I dtheta1); p_G_O1 -> p_G_O1 + dp1 - R_G_I1 [p_I_O]x dtheta1.
  out.H_clone1.block<3, 3>(rot, rot) = Jr_inv * R_O_I;
  out.H_clone1.block<3, 3>(pos, rot) = -T_G_O0.R.transpose() * T_G_I1.R * skew(T_I_O.p);
  out.H_clone1.block<3, 3>(pos, pos) = T_G_O0.R.transpose();
  // xi: with a = J_theta dxi and E0 = dR~^T dR_h, r = Log(Exp(-a - J_theta dxi') E0)
  //   ~ r + Jr^-1(r) E0^T y,  y = -Jr(-a) J_theta dxi'.
  const Mat3 E0 = inc.T_Ob_Oe.R.transpose() * dR_h;
  out.H_xi.middleRows<3>(rot) = -Jr_inv * E0.transpose() * rightJacobian(-(J_theta * dxi)) * J_theta;
  out.H_xi.middleRows<3>(pos) = -J_p;

  return out;
}

}  // namespace skidvio
