#pragma once
/// Rank-revealing Cholesky of a symmetric positive semidefinite matrix:
/// Pi A Pi^T = L L^T with diagonal pivoting (the largest remaining diagonal
/// first), stopped when the remaining diagonal is at most the tolerance, so L
/// has rank(A) columns (LAPACK's dpstrf, unblocked). A factor F with
/// A = F F^T whose columns are few and well scaled, for the information
/// form of an EKF update (State::updateInformation).
#include "core/types.h"

namespace skidvio {

struct PivotedCholesky {
  /// The default of LAPACK's dpstrf: size x machine epsilon x the largest diagonal.
  static double defaultTolerance(const Eigen::Ref<const MatX>& A);

  /// Factorizes A (square; only its lower triangle is read) in place: on
  /// return the first `rank` columns of A's lower triangle hold L, in pivot
  /// order (row i of L is row pivot[i] of A); the rest of A is work.
  /// `pivot` receives A.rows() indices. Returns the rank: the number of pivots
  /// above `tolerance` (negative: defaultTolerance). No allocation.
  static int factorizeInPlace(Eigen::Ref<MatX> A, int* pivot, double tolerance = -1.0);
};

}  // namespace skidvio
