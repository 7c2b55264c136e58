#include "filter/common_mode_speed_bias.h"

#include "core/so3.h"

namespace skidvio {

CommonModeSpeedNoise commonModeSpeedNoise(const OdometryIncrement& increment, const Vec2& o,
                                          double speed_density) {
  CommonModeSpeedNoise out;
  const double duration_s = toSeconds(increment.t_end_ns - increment.t_begin_ns);
  if (!(duration_s > 0.0)) return out;
  // A step small against any speed, large against rounding (the functions
  // are smooth in the speeds: the arc integration at constant speeds).
  constexpr double kStep = 1e-3;  // m/s
  // The residual sees c on both tracks; the Jacobian sees it after the yaw
  // matching has taken out its differential part: alpha_r (o_r + c + d) -
  // alpha_l (o_l + c - d) keeps its yaw for d = c (alpha_l - alpha_r) /
  // (alpha_l + alpha_r), so the speeds move along (2 alpha_r, 2 alpha_l) / sum.
  const double a_l = increment.xi_lin(XiIndex::alpha_l), a_r = increment.xi_lin(XiIndex::alpha_r);
  const Vec2 jacobian_shift = kStep * Vec2(2.0 * a_r, 2.0 * a_l) / (a_l + a_r);
  const Vec2 residual_shift(kStep, kStep);
  const OdometryIncrement plus = constantSpeedIncrement(increment, o + residual_shift);
  const OdometryIncrement minus = constantSpeedIncrement(increment, o - residual_shift);
  // r = [Log(dR~^T dR_h); dp_h - dp~] moves against the increment; H_xi ~ -d/dxi.
  const Mat3 dR = minus.T_Ob_Oe.R.transpose() * plus.T_Ob_Oe.R;
  out.d_r_d_c.segment<3>(kPoseRotOffset) = -Log(dR) / (2.0 * kStep);
  out.d_r_d_c.segment<3>(kPosePosOffset) = -(plus.T_Ob_Oe.p - minus.T_Ob_Oe.p) / (2.0 * kStep);
  out.d_H_xi_d_c = -(constantSpeedIncrement(increment, o + jacobian_shift).d_pose_d_xi -
                     constantSpeedIncrement(increment, o - jacobian_shift).d_pose_d_xi) /
                   (2.0 * kStep);
  out.variance = speed_density * speed_density / (2.0 * duration_s);
  return out;
}

VecX commonModeBiasCorrection(const MatX& P_x_xi, const MatX& S, const CommonModeSpeedNoise& noise) {
  VecX out;
  commonModeBiasCorrection(P_x_xi, S, noise, out);
  return out;
}

void commonModeBiasCorrection(const Eigen::Ref<const MatX>& P_x_xi, const MatX& S, const CommonModeSpeedNoise& noise,
                              VecX& out, Eigen::LDLT<MatX>* ldlt) {
  Eigen::LDLT<MatX> local;
  Eigen::LDLT<MatX>& S_ldlt = ldlt != nullptr ? *ldlt : local;
  S_ldlt.compute(S);
  const Vec6 S_inv_g = S_ldlt.solve(noise.d_r_d_c);
  const Vec5 G_t_S_inv_g = noise.d_H_xi_d_c.transpose() * S_inv_g;
  // The product, then the scale: the order in which Eigen evaluated the
  // one-expression form, so the result is the same to the bit.
  out.resize(P_x_xi.rows());
  out.noalias() = P_x_xi * G_t_S_inv_g;
  out *= noise.variance;
}

}  // namespace skidvio
