#include "tools/ba/odometry_factor.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <stdexcept>

#include "tools/ba/ba_parameters.h"
#include "tools/ba/factor_jacobians.h"

namespace skidvio::ba {

OdometryFactor::OdometryFactor(const OdometryIncrement& increment, const Pose& T_I_O, double floor_sigma)
    : increment_(increment), T_I_O_(T_I_O) {
  const Eigen::LLT<Mat6> llt(increment.covariance + Mat6::Identity() * floor_sigma * floor_sigma);
  sqrt_information_ = llt.matrixL().solve(Mat6::Identity());
}

bool OdometryFactor::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const Pose T_G_I0 = poseFromParams(parameters[0]);
  const Xi xi = Eigen::Map<const Xi>(parameters[1]);
  const Pose T_G_I1 = poseFromParams(parameters[2]);
  const OdometryResidual res = odometryResidual(T_G_I0, T_G_I1, T_I_O_, increment_, xi, jacobians != nullptr);
  Eigen::Map<Vec6>{residuals} = sqrt_information_ * res.r;
  if (!jacobians) return true;
  setPoseJacobian<6>(jacobians[0], sqrt_information_ * res.H_clone0);
  setJacobian<6, 5>(jacobians[1], sqrt_information_ * res.H_xi);
  setPoseJacobian<6>(jacobians[2], sqrt_information_ * res.H_clone1);
  return true;
}

Vec5 commonModeCompensationGradient(const CommonModeSpeedNoise& noise, const Mat6& sqrt_information) {
  const Mat65 SG = sqrt_information * noise.d_H_xi_d_c;
  const Vec6 Sg = sqrt_information * noise.d_r_d_c;
  return -(SG.transpose() * Sg) * noise.variance;
}

LinearCostTerm::LinearCostTerm(const VecX& gradient, const VecX& x_ref)
    : gradient_(gradient), x_ref_(x_ref), K_(std::max(1e3 * gradient.norm(), 1e-150)) {
  if (gradient.size() != x_ref.size()) throw std::invalid_argument("LinearCostTerm: sizes differ");
  mutable_parameter_block_sizes()->push_back(static_cast<int>(gradient.size()));
  set_num_residuals(1);
}

bool LinearCostTerm::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const Eigen::Map<const VecX> x(parameters[0], x_ref_.size());
  residuals[0] = K_ + gradient_.dot(x - x_ref_) / K_;
  if (jacobians && jacobians[0]) Eigen::Map<VecX>(jacobians[0], x_ref_.size()) = gradient_ / K_;
  return true;
}

}  // namespace skidvio::ba
