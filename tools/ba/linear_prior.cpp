#include "tools/ba/linear_prior.h"

#include <Eigen/Cholesky>
#include <memory>
#include <stdexcept>

namespace skidvio::ba {
namespace {

using RowMajorMatX = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// (P^T P)^-1 P^T of the manifold's PlusJacobian P at x (ambient x tangent):
// the ambient Jacobian A = J_tangent * this satisfies A P = J_tangent.
MatX plusJacobianPseudoInverse(const ParameterBlock& b, const double* x) {
  if (!b.manifold) return MatX::Identity(b.ambient_size, b.ambient_size);
  RowMajorMatX P(b.ambient_size, b.tangentSize());
  b.manifold->PlusJacobian(x, P.data());
  return (P.transpose() * P).ldlt().solve(P.transpose());
}

}  // namespace

LinearPrior::LinearPrior(std::vector<ParameterBlock> blocks, std::vector<std::vector<double>> lin_points, MatX J,
                         VecX r0)
    : blocks_(std::move(blocks)), lin_points_(std::move(lin_points)), J_(std::move(J)), r0_(std::move(r0)) {
  int offset = 0;
  for (const ParameterBlock& b : blocks_) {
    tangent_offsets_.push_back(offset);
    offset += b.tangentSize();
    mutable_parameter_block_sizes()->push_back(b.ambient_size);
  }
  if (lin_points_.empty())
    for (const ParameterBlock& b : blocks_) lin_points_.emplace_back(b.x, b.x + b.ambient_size);
  if (J_.cols() != offset || J_.rows() != r0_.size() || lin_points_.size() != blocks_.size())
    throw std::invalid_argument("LinearPrior: J, r0 and the blocks do not agree in size");
  set_num_residuals(static_cast<int>(r0_.size()));
}

const std::vector<double>* LinearPrior::linearizationPointOf(const double* x) const {
  for (std::size_t i = 0; i < blocks_.size(); ++i)
    if (blocks_[i].x == x) return &lin_points_[i];
  return nullptr;
}

bool LinearPrior::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  Eigen::Map<VecX> r(residuals, num_residuals());
  r = r0_;
  for (std::size_t i = 0; i < blocks_.size(); ++i) {
    const ParameterBlock& b = blocks_[i];
    const int n = b.tangentSize();
    VecX dx(n);
    if (b.manifold) {
      b.manifold->Minus(parameters[i], lin_points_[i].data(), dx.data());
    } else {
      for (int k = 0; k < n; ++k) dx(k) = parameters[i][k] - lin_points_[i][k];
    }
    r += J_.middleCols(tangent_offsets_[i], n) * dx;
  }
  if (!jacobians) return true;
  for (std::size_t i = 0; i < blocks_.size(); ++i) {
    if (!jacobians[i]) continue;
    const ParameterBlock& b = blocks_[i];
    Eigen::Map<RowMajorMatX> A(jacobians[i], num_residuals(), b.ambient_size);
    A = J_.middleCols(tangent_offsets_[i], b.tangentSize()) * plusJacobianPseudoInverse(b, parameters[i]);
  }
  return true;
}

std::unique_ptr<LinearPrior> gaussianPrior(std::vector<ParameterBlock> blocks, const MatX& covariance) {
  const Eigen::LLT<MatX> llt(covariance);
  if (llt.info() != Eigen::Success) throw std::invalid_argument("gaussianPrior: covariance not positive definite");
  MatX J = llt.matrixL().solve(MatX::Identity(covariance.rows(), covariance.cols()));
  return std::make_unique<LinearPrior>(std::move(blocks), std::vector<std::vector<double>>{}, std::move(J),
                                       VecX::Zero(covariance.rows()));
}

}  // namespace skidvio::ba
