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

Vec2 anchoredReprojection(const Pose& T_G_Ih, const Pose& T_G_Ij, const Pose& T_I_C, const Vec3& p_Ch,
                          const Vec2& xy_target, double inv_sigma, Eigen::Matrix<double, 2, 6>* d_host,
                          Eigen::Matrix<double, 2, 6>* d_target, Mat23* d_p_Ch) {
  const Vec3 p_Ih = T_I_C * p_Ch;
  const Vec3 p_G = T_G_Ih * p_Ih;
  const Vec3 p_Ij = T_G_Ij.R.transpose() * (p_G - T_G_Ij.p);
  const Vec3 p_Cj = T_I_C.R.transpose() * (p_Ij - T_I_C.p);
  const double z = p_Cj.z();
  const Vec2 r = inv_sigma * (p_Cj.head<2>() / z - xy_target);
  if (!d_host && !d_target && !d_p_Ch) return r;
  Mat23 d_r_d_pCj;
  d_r_d_pCj << 1.0 / z, 0.0, -p_Cj.x() / (z * z), 0.0, 1.0 / z, -p_Cj.y() / (z * z);
  d_r_d_pCj *= inv_sigma;
  const Mat23 d_r_d_pIj = d_r_d_pCj * T_I_C.R.transpose();
  const Mat23 d_r_d_pG = d_r_d_pIj * T_G_Ij.R.transpose();
  if (d_host) {
    // Host: R_h Exp(dtheta) moves p_G by -R_h [p_Ih]x dtheta; p_h additive.
    d_host->leftCols<3>() = -d_r_d_pG * T_G_Ih.R * skew(p_Ih);
    d_host->rightCols<3>() = d_r_d_pG;
  }
  if (d_target) {
    // Target: R_j Exp(dtheta) moves p_Ij by [p_Ij]x dtheta; p_j: -R_j^T.
    d_target->leftCols<3>() = d_r_d_pIj * skew(p_Ij);
    d_target->rightCols<3>() = -d_r_d_pG;
  }
  if (d_p_Ch) *d_p_Ch = d_r_d_pG * T_G_Ih.R * T_I_C.R;
  return r;
}

bool ReprojectionFactor::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const double rho = parameters[2][0];
  Eigen::Matrix<double, 2, 6> d_host, d_target;
  Mat23 d_p_Ch;
  const bool J = jacobians != nullptr;
  Eigen::Map<Vec2>{residuals} =
      anchoredReprojection(poseFromParams(parameters[0]), poseFromParams(parameters[1]), T_I_C_, bearing_host_ / rho,
                           xy_target_, inv_sigma_, J ? &d_host : nullptr, J ? &d_target : nullptr, J ? &d_p_Ch : nullptr);
  if (!J) return true;
  setPoseJacobian<2>(jacobians[0], d_host);
  setPoseJacobian<2>(jacobians[1], d_target);
  setJacobian<2, 1>(jacobians[2], Vec2(d_p_Ch * (-bearing_host_ / (rho * rho))));
  return true;
}

BearingReprojectionFactor::BearingReprojectionFactor(const Vec2& xy_target, const Pose& T_I_C, double sigma_normalized)
    : xy_target_(xy_target), T_I_C_(T_I_C), inv_sigma_(1.0 / sigma_normalized) {}

double BearingReprojectionFactor::targetDepth(const double* pose_h, const double* pose_j, const double* abr) const {
  const Vec3 p_Ch = Vec3(abr[0], abr[1], 1.0) / abr[2];
  return ((poseFromParams(pose_j) * T_I_C_).inverse() * ((poseFromParams(pose_h) * T_I_C_) * p_Ch)).z();
}

bool BearingReprojectionFactor::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const double* abr = parameters[2];
  const double rho = abr[2];
  const Vec3 bearing(abr[0], abr[1], 1.0);
  Eigen::Matrix<double, 2, 6> d_host, d_target;
  Mat23 d_p_Ch;
  const bool J = jacobians != nullptr;
  Eigen::Map<Vec2>{residuals} =
      anchoredReprojection(poseFromParams(parameters[0]), poseFromParams(parameters[1]), T_I_C_, bearing / rho,
                           xy_target_, inv_sigma_, J ? &d_host : nullptr, J ? &d_target : nullptr, J ? &d_p_Ch : nullptr);
  if (!J) return true;
  setPoseJacobian<2>(jacobians[0], d_host);
  setPoseJacobian<2>(jacobians[1], d_target);
  // p_Ch = [alpha, beta, 1] / rho.
  Mat3 d_p_Ch_d_abr = Mat3::Zero();
  d_p_Ch_d_abr(0, 0) = d_p_Ch_d_abr(1, 1) = 1.0 / rho;
  d_p_Ch_d_abr.col(2) = -bearing / (rho * rho);
  setJacobian<2, 3>(jacobians[2], Mat23(d_p_Ch * d_p_Ch_d_abr));
  return true;
}

bool HostBearingFactor::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  residuals[0] = inv_sigma_ * (parameters[0][0] - xy_host_.x());
  residuals[1] = inv_sigma_ * (parameters[0][1] - xy_host_.y());
  if (jacobians && jacobians[0]) {
    Mat23 J = Mat23::Zero();
    J(0, 0) = J(1, 1) = inv_sigma_;
    setJacobian<2, 3>(jacobians[0], J);
  }
  return true;
}

}  // namespace skidvio::ba
