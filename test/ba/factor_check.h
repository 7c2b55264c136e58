#pragma once
/// Checks a Ceres cost function's Jacobians against central differences in
/// the tangent space of each parameter block (through the block's manifold
/// Plus), the way the solver uses them: analytic = ambient Jacobian x
/// PlusJacobian (tools/ba/pose_manifold.h).
#include <ceres/cost_function.h>
#include <ceres/manifold.h>

#include <string>
#include <vector>

#include "support/numerical_jacobian.h"

namespace skidvio::test {

struct BlockValue {
  std::vector<double> x;
  const ceres::Manifold* manifold = nullptr;  ///< null: Euclidean
  int tangentSize() const { return manifold ? manifold->TangentSize() : static_cast<int>(x.size()); }
};

inline VecX evaluateResidual(const ceres::CostFunction& f, const std::vector<BlockValue>& blocks) {
  std::vector<const double*> params;
  for (const BlockValue& b : blocks) params.push_back(b.x.data());
  VecX r(f.num_residuals());
  REQUIRE(f.Evaluate(params.data(), r.data(), nullptr));
  return r;
}

/// The tangent Jacobians of f at `blocks`, block by block.
inline std::vector<MatX> analyticTangentJacobians(const ceres::CostFunction& f, const std::vector<BlockValue>& blocks) {
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const int m = f.num_residuals();
  std::vector<const double*> params;
  std::vector<RowMajor> J(blocks.size());
  std::vector<double*> J_ptrs;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    params.push_back(blocks[i].x.data());
    J[i].resize(m, static_cast<int>(blocks[i].x.size()));
    J_ptrs.push_back(J[i].data());
  }
  VecX r(m);
  REQUIRE(f.Evaluate(params.data(), r.data(), J_ptrs.data()));
  std::vector<MatX> out;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    const BlockValue& b = blocks[i];
    if (!b.manifold) {
      out.push_back(J[i]);
      continue;
    }
    RowMajor P(b.x.size(), b.tangentSize());
    b.manifold->PlusJacobian(b.x.data(), P.data());
    out.push_back(J[i] * P);
  }
  return out;
}

inline MatX numericTangentJacobian(const ceres::CostFunction& f, const std::vector<BlockValue>& blocks, std::size_t i,
                                   double h = 1e-6) {
  return numericalJacobian(
      [&](const VecX& d) -> VecX {
        std::vector<BlockValue> moved = blocks;
        if (blocks[i].manifold) {
          blocks[i].manifold->Plus(blocks[i].x.data(), d.data(), moved[i].x.data());
        } else {
          for (int k = 0; k < d.size(); ++k) moved[i].x[k] += d(k);
        }
        return evaluateResidual(f, moved);
      },
      blocks[i].tangentSize(), h);
}

/// Every block's tangent Jacobian of f against central differences.
inline void checkFactorJacobians(const ceres::CostFunction& f, const std::vector<BlockValue>& blocks,
                                 double abs_tol = 1e-6, double rel_tol = 1e-5, const std::string& what = "factor") {
  const std::vector<MatX> analytic = analyticTangentJacobians(f, blocks);
  for (std::size_t i = 0; i < blocks.size(); ++i)
    requireJacobianNear(analytic[i], numericTangentJacobian(f, blocks, i), abs_tol, rel_tol,
                        what + " block " + std::to_string(i));
}

}  // namespace skidvio::test
