#include "tools/ba/reprojection_factor.h"

#include "tools/ba/ba_parameters.h"
#include "tools/ba/factor_jacobians.h"

namespace skidvio::ba {

ReprojectionFactor::ReprojectionFactor(const Vec2& xy_host, const Vec2& xy_target, const Pose& T_I_C,
                                       double sigma_normalized)
    : bearing_host_(xy_host.x(), xy_host.y(), 1.0),
      xy_target_(xy_target),
      T_I_C_(T_I_C),
      inv_sigma_(1.0 / sigma_normalized) {}

double ReprojectionFactor::targetDepth(const double* pose_h, const double* pose_j, double rho) const {
  const Pose T_G_Ch = poseFromParams(pose_h) * T_I_C_;
  const Pose T_G_Cj = poseFromParams(pose_j) * T_I_C_;
  return (T_G_Cj.inverse() * (T_G_Ch * Vec3(bearing_host_ / rho))).z();
}

bool ReprojectionFactor::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const Pose T_G_Ih = poseFromParams(parameters[0]);
  const Pose T_G_Ij = poseFromParams(parameters[1]);
  const double rho = parameters[2][0];
  const Vec3 p_Ch = bearing_host_ / rho;
  const Vec3 p_Ih = T_I_C_ * p_Ch;
  const Vec3 p_G = T_G_Ih * p_Ih;
  const Vec3 p_Ij = T_G_Ij.R.transpose() * (p_G - T_G_Ij.p);
  const Vec3 p_Cj = T_I_C_.R.transpose() * (p_Ij - T_I_C_.p);
  const double z = p_Cj.z();
  Eigen::Map<Vec2> r(residuals);
  r = inv_sigma_ * (p_Cj.head<2>() / z - xy_target_);
  if (!jacobians) return true;
  Mat23 d_r_d_pCj;
  d_r_d_pCj << 1.0 / z, 0.0, -p_Cj.x() / (z * z), 0.0, 1.0 / z, -p_Cj.y() / (z * z);
  d_r_d_pCj *= inv_sigma_;
  const Mat23 d_r_d_pIj = d_r_d_pCj * T_I_C_.R.transpose();
  const Mat23 d_r_d_pG = d_r_d_pIj * T_G_Ij.R.transpose();
  Eigen::Matrix<double, 2, 6> d_host, d_target;
  // Host: R_h Exp(dtheta) moves p_G by -R_h [p_Ih]x dtheta; p_h additive.
  d_host.leftCols<3>() = -d_r_d_pG * T_G_Ih.R * skew(p_Ih);
  d_host.rightCols<3>() = d_r_d_pG;
  // Target: R_j Exp(dtheta) moves p_Ij by [p_Ij]x dtheta; p_j: -R_j^T.
  d_target.leftCols<3>() = d_r_d_pIj * skew(p_Ij);
  d_target.rightCols<3>() = -d_r_d_pG;
  const Vec2 d_rho = d_r_d_pG * T_G_Ih.R * T_I_C_.R * (-bearing_host_ / (rho * rho));
  setPoseJacobian<2>(jacobians[0], d_host);
  setPoseJacobian<2>(jacobians[1], d_target);
  setJacobian<2, 1>(jacobians[2], d_rho);
  return true;
}

}  // namespace skidvio::ba
