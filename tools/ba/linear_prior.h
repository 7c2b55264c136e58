#pragma once
/// The dense linear prior that marginalization leaves (docs/ba.md
/// "Marginalization"; Sibley et al. 2010, Leutenegger et al. 2015 (OKVIS)):
///   r = r0 + J (x [-] x_lin),   cost 1/2 |r|^2 = 1/2 dx^T H dx + g^T dx + const,
/// over the kept blocks, with J^T J = H and J^T r0 = g. The linearization
/// point x_lin is fixed when the prior is made (first-estimate Jacobians):
/// J never changes, so the prior adds no information along directions the
/// measurements did not observe when they were marginalized.
/// It also serves as the Gaussian prior of the first keyframe.
#include <ceres/cost_function.h>

#include <vector>

#include "core/types.h"
#include "tools/ba/residual_term.h"

namespace skidvio::ba {

class LinearPrior : public ceres::CostFunction {
 public:
  /// blocks: the kept blocks (their current values are the linearization
  /// point unless lin_points gives one per block); J: rows x sum of tangent sizes.
  LinearPrior(std::vector<ParameterBlock> blocks, std::vector<std::vector<double>> lin_points, MatX J, VecX r0);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

  const std::vector<ParameterBlock>& blocks() const { return blocks_; }
  const std::vector<std::vector<double>>& linearizationPoints() const { return lin_points_; }
  /// The linearization point of block x, or null when x is not in the prior.
  const std::vector<double>* linearizationPointOf(const double* x) const;
  const MatX& jacobian() const { return J_; }
  const VecX& r0() const { return r0_; }
  /// H = J^T J over the blocks' tangents.
  MatX information() const { return J_.transpose() * J_; }
  ResidualTerm term() const { return {this, nullptr, blocks_}; }

 private:
  std::vector<ParameterBlock> blocks_;
  std::vector<std::vector<double>> lin_points_;
  std::vector<int> tangent_offsets_;
  MatX J_;
  VecX r0_;
};

/// A Gaussian prior N(x_mean, covariance) on blocks whose current values are
/// x_mean: r = L^-1 (x [-] x_mean) with covariance = L L^T (tangent order).
std::unique_ptr<LinearPrior> gaussianPrior(std::vector<ParameterBlock> blocks, const MatX& covariance);

}  // namespace skidvio::ba
