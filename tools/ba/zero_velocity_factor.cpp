#include "tools/ba/zero_velocity_factor.h"

#include "tools/ba/ba_parameters.h"
#include "tools/ba/factor_jacobians.h"

namespace skidvio::ba {

bool ZeroVelocityFactor::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const ImuState x = imuStateFromParams(parameters[0], parameters[1]);
  const Vec3 v_I = x.R_G_I.transpose() * x.v_G_I;
  Eigen::Map<Vec6> r(residuals);
  r.head<3>() = inv_sigma_v_ * v_I;
  r.tail<3>() = inv_sigma_g_ * (x.b_g - mean_w_m_);
  if (!jacobians) return true;
  // R Exp(dtheta): R^T v -> (I - [dtheta]x) R^T v = R^T v + [R^T v]x dtheta.
  Mat6 d_pose = Mat6::Zero();
  d_pose.block<3, 3>(0, kPoseRotOffset) = inv_sigma_v_ * skew(v_I);
  Eigen::Matrix<double, 6, 9> d_sb = Eigen::Matrix<double, 6, 9>::Zero();
  d_sb.block<3, 3>(0, SpeedBias::kVel) = inv_sigma_v_ * x.R_G_I.transpose();
  d_sb.block<3, 3>(3, SpeedBias::kBg) = inv_sigma_g_ * Mat3::Identity();
  setPoseJacobian<6>(jacobians[0], d_pose);
  setJacobian<6, 9>(jacobians[1], d_sb);
  return true;
}

}  // namespace skidvio::ba
