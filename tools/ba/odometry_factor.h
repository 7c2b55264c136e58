#pragma once
/// The ICR odometry factor between consecutive keyframes i and j (paper eqs.
/// propagated_raw and ICR Ki; DESIGN.md section 6): the filter's
/// preintegrated wheel increment (filter/odometry_preintegrator.h) against the
/// keyframes' relative odometer pose, with xi_i (the xi in force over the
/// interval) through the increment's first-order xi Jacobian. The residual and
/// its Jacobians are the filter's odometryResidual (filter/odometry_residual.h);
/// here whitened by the increment's covariance.
/// Parameters: pose_i, xi_i, pose_j.
#include <ceres/sized_cost_function.h>

#include "filter/common_mode_speed_bias.h"
#include "filter/odometry_residual.h"

namespace skidvio::ba {

class OdometryFactor : public ceres::SizedCostFunction<6, 7, 5, 7> {
 public:
  /// increment.d_pose_d_xi is used as given (the caller may have denoised it).
  /// floor_sigma (rad and m) is added in quadrature to every component of the
  /// increment's covariance before whitening: the wheel noise alone gives a
  /// rank-deficient planar covariance (v_y = -X_v w_z: lateral and yaw share
  /// one noise), singular for a robot parked or driving straight.
  OdometryFactor(const OdometryIncrement& increment, const Pose& T_I_O, double floor_sigma = 0.0);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;
  const OdometryIncrement& increment() const { return increment_; }
  /// The whitening of the residual (6x6, with the floor).
  const Mat6& sqrtInformation() const { return sqrt_information_; }

 private:
  OdometryIncrement increment_;
  Pose T_I_O_;
  Mat6 sqrt_information_;
};

/// The BA's form of the filter's common-mode speed bias compensation
/// (filter/common_mode_speed_bias.h, docs/odometry_constraint.md): the noise c
/// of the interval's mean wheel speed is in both the factor's xi Jacobian
/// (H_xi = H_xi(0) + G c) and its residual (r = r(0) + g c), so the factor's
/// gradient on xi, H_xi^T W r, has the expected spurious part G^T W g
/// sigma_c^2 (W = the factor's information), which shrinks alpha_l and alpha_r
/// together. Returns the gradient that cancels it, -G^T W g sigma_c^2 (for
/// LinearCostTerm on the interval's xi).
Vec5 commonModeCompensationGradient(const CommonModeSpeedNoise& noise, const Mat6& sqrt_information);

/// A cost linear in one block of size N, gradient^T (x - x_ref) + constant,
/// as the one residual e = K + (gradient / K)^T (x - x_ref): e^2 / 2 has the
/// gradient `gradient` at x_ref and the curvature gradient gradient^T / K^2,
/// 1e-6 along the gradient's direction with K = 1e3 |gradient| (nothing
/// against the information of any block it is put on). The constant K^2 / 2
/// moves no estimate. Parameters: x.
class LinearCostTerm : public ceres::CostFunction {
 public:
  LinearCostTerm(const VecX& gradient, const VecX& x_ref);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;
  const VecX& gradient() const { return gradient_; }

 private:
  VecX gradient_, x_ref_;
  double K_ = 1.0;
};

}  // namespace skidvio::ba
