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
  // Yaw in wheel units (docs/odometry_constraint.md, "Yaw row in wheel
  // units"): the wheel yaw is (integral of alpha_r o_r - alpha_l o_l) / dY, so
  // its noise scales with 1/dY and the dY column of the plain yaw row is
  // yaw~/dY, proportional to the noisy wheel yaw. Regressing on it shrinks
  // 1/dY toward zero on gentle arcs (errors in variables). Scaling the yaw row
  // by s = dY(xi) / dY(xi_lin) makes the wheel noise independent of xi and the
  // dY column proportional to the clones' yaw. s = 1 at xi = xi_lin.
  const int yaw = kPoseRotOffset + 2;
  const double dY_lin = inc.xi_lin(XiIndex::Y_l) - inc.xi_lin(XiIndex::Y_r);
  const double s = (xi(XiIndex::Y_l) - xi(XiIndex::Y_r)) / dY_lin;
  const double r_yaw = out.r(yaw);  // unscaled, for the Jacobian below
  out.r(yaw) *= s;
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

  // The yaw row scaled by s (product rule for xi).
  Vec5 d_s_d_xi = Vec5::Zero();
  d_s_d_xi(XiIndex::Y_l) = 1.0 / dY_lin;
  d_s_d_xi(XiIndex::Y_r) = -1.0 / dY_lin;
  out.H_xi.row(yaw) = s * out.H_xi.row(yaw) + r_yaw * d_s_d_xi.transpose();
  out.H_clone0.row(yaw) *= s;
  out.H_clone1.row(yaw) *= s;
  return out;
}

}  // namespace skidvio
