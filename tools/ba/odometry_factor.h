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

 private:
  OdometryIncrement increment_;
  Pose T_I_O_;
  Mat6 sqrt_information_;
};

}  // namespace skidvio::ba
