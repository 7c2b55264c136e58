#pragma once
/// First-estimate Jacobians for the factors that touch the prior's variables
/// (docs/ba.md "Marginalization"; Dong-Si and Mourikis 2011, Huang et al.
/// 2010): the residual at the current estimates, the Jacobians with the
/// prior's blocks at the prior's linearization points. The prior's Jacobian
/// is fixed there; factors relinearized elsewhere beside it would see a
/// different nullspace, and the window would gain information along the
/// global yaw and position that no measurement gives (measured: a 42 deg
/// yaw drift and position NEES 268 on wheel-inertial `hills` seed 50).
#include <ceres/cost_function.h>

#include <vector>

namespace skidvio::ba {

class FirstEstimateJacobians : public ceres::CostFunction {
 public:
  /// fej_points: per parameter block of `inner`, its linearization point
  /// (ambient values) or null to use the current value.
  FirstEstimateJacobians(const ceres::CostFunction* inner, std::vector<const double*> fej_points);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  const ceres::CostFunction* inner_;
  std::vector<const double*> fej_points_;
};

}  // namespace skidvio::ba
