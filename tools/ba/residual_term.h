#pragma once
/// A residual block of the window as the marginalization and the covariance
/// see it: the factor, its robust loss, and its parameter blocks, each with
/// its manifold (docs/ba.md "Marginalization").
#include <ceres/cost_function.h>
#include <ceres/loss_function.h>
#include <ceres/manifold.h>

#include <vector>

namespace skidvio::ba {

struct ParameterBlock {
  double* x = nullptr;
  int ambient_size = 0;
  const ceres::Manifold* manifold = nullptr;  ///< null: Euclidean
  /// Held constant (e.g. xi in the ordinary mode): no tangent, no columns.
  bool constant = false;
  /// A landmark: in its own reprojection terms only, so its block of the
  /// information matrix is eliminated on its own (marginalCovariance).
  bool landmark = false;
  int tangentSize() const { return constant ? 0 : manifold ? manifold->TangentSize() : ambient_size; }
};

struct ResidualTerm {
  const ceres::CostFunction* cost = nullptr;
  const ceres::LossFunction* loss = nullptr;  ///< null: squared loss
  std::vector<ParameterBlock> blocks;         ///< in the cost function's order
};

}  // namespace skidvio::ba
