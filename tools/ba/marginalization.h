#pragma once
/// Linearization of residual terms into a dense Gauss-Newton system, the
/// Schur complement, and the marginalization of blocks into a LinearPrior
/// (docs/ba.md "Marginalization").
///
/// Every term is evaluated at the blocks' current values; its ambient
/// Jacobians are taken to the tangent through the manifolds' PlusJacobian. A
/// robust loss weights the term by sqrt(rho'(|r|^2)) (iteratively reweighted
/// least squares, the first-order part of Triggs et al.'s correction).
#include <functional>
#include <memory>
#include <unordered_map>
#include <vector>

#include "tools/ba/linear_prior.h"

namespace skidvio::ba {

/// 1/2 dx^T H dx + g^T dx over the blocks' tangents, in `blocks` order.
struct LinearSystem {
  std::vector<ParameterBlock> blocks;
  std::vector<int> offsets;  ///< tangent offset of each block
  int dim = 0;
  MatX H;
  VecX g;
  std::unordered_map<const double*, int> index;  ///< block -> position in `blocks`
  /// Index of block x in `blocks`, -1 if absent.
  int indexOf(const double* x) const;
};

/// Evaluates `term` at its blocks' current values: the residual (no robust
/// loss) and one Jacobian per block in its tangent (m x 0 for a constant
/// block). Throws if the factor fails to evaluate.
VecX evaluateTangent(const ResidualTerm& term, std::vector<MatX>* J);

/// The linearization point of a block (null: its current value). With one,
/// the system is expressed in dx = x [-] x_lin: each term's residual is moved
/// to r - J (x [-] x_lin) (first order), so the kept blocks of an earlier
/// prior keep its linearization point.
using LinearizationPointOf = std::function<const std::vector<double>*(const double*)>;

/// The system of `terms`, blocks ordered as `first` (which must all appear
/// in the terms) and then the others in the order they are met.
LinearSystem linearize(const std::vector<ResidualTerm>& terms, const std::vector<double*>& first,
                       const LinearizationPointOf& lin_point = {});

/// Eliminates the first n tangent dimensions: H_kk - H_km H_mm^+ H_mk,
/// g_k - H_km H_mm^+ g_m. H_mm^+ is the pseudo-inverse of the Jacobi-scaled
/// H_mm over eigenvalues above 1e-12 of its largest (a direction no term
/// constrains adds nothing). Unscaled, a relative threshold dropped the weak
/// directions (xi, m against the biases' 1e10) and left their information
/// in the prior: a 42 deg yaw drift on wheel-inertial `hills`.
void schurComplement(const MatX& H, const VecX& g, int n, MatX* H_kept, VecX* g_kept);

/// Marginalizes the blocks `marginalized` out of `terms` (every term that
/// touches them, and the previous prior's term if it does): the returned
/// prior is over the terms' other blocks, linearized at old_prior's points
/// for the blocks it already had (keep_linearization_points, FEJ) and at the
/// current values for the others (all of them without FEJ).
std::unique_ptr<LinearPrior> marginalize(const std::vector<ResidualTerm>& terms,
                                         const std::vector<double*>& marginalized, const LinearPrior* old_prior,
                                         bool keep_linearization_points = true);

/// The covariance of `wanted` (tangent order, blocks concatenated) given the
/// terms: the inverse of the Schur complement of everything else.
MatX marginalCovariance(const std::vector<ResidualTerm>& terms, const std::vector<double*>& wanted);

}  // namespace skidvio::ba
