#include "support/givens_triangularization.h"

#include <Eigen/Jacobi>

namespace skidvio {

void givensTriangularizeInPlace(MatX& A, MatX* carried, VecX& r) {
  const Eigen::Index m = A.rows();
  const Eigen::Index n = A.cols();
  Eigen::JacobiRotation<double> G;
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = m - 1; i > j; --i) {
      if (A(i, j) == 0.0) continue;
      G.makeGivens(A(i - 1, j), A(i, j));
      // Columns left of j are already zero in rows i-1 and i.
      A.block(i - 1, j, 2, n - j).applyOnTheLeft(0, 1, G.adjoint());
      A(i, j) = 0.0;  // exactly, not rounding: later rotations skip it
      if (carried) carried->applyOnTheLeft(i - 1, i, G.adjoint());
      r.applyOnTheLeft(i - 1, i, G.adjoint());
    }
  }
}

}  // namespace skidvio
