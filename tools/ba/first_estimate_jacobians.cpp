#include "tools/ba/first_estimate_jacobians.h"

#include <Eigen/Core>

namespace skidvio::ba {

FirstEstimateJacobians::FirstEstimateJacobians(const ceres::CostFunction* inner, std::vector<const double*> fej_points)
    : inner_(inner), fej_points_(std::move(fej_points)) {
  *mutable_parameter_block_sizes() = inner->parameter_block_sizes();
  set_num_residuals(inner->num_residuals());
}

bool FirstEstimateJacobians::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  if (!inner_->Evaluate(parameters, residuals, nullptr)) return false;
  if (!jacobians) return true;
  std::vector<const double*> at_first(fej_points_.size());
  for (std::size_t i = 0; i < fej_points_.size(); ++i) at_first[i] = fej_points_[i] ? fej_points_[i] : parameters[i];
  Eigen::VectorXd unused(num_residuals());
  return inner_->Evaluate(at_first.data(), unused.data(), jacobians);
}

}  // namespace skidvio::ba
