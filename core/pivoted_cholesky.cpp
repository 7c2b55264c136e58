#include "core/pivoted_cholesky.h"

#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <utility>

namespace skidvio {

double PivotedCholesky::defaultTolerance(const Eigen::Ref<const MatX>& A) {
  if (A.rows() == 0) return 0.0;
  return static_cast<double>(A.rows()) * std::numeric_limits<double>::epsilon() * A.diagonal().maxCoeff();
}

int PivotedCholesky::factorizeInPlace(Eigen::Ref<MatX> A, int* pivot, double tolerance) {
  const int n = static_cast<int>(A.rows());
  if (A.cols() != n) throw std::invalid_argument("PivotedCholesky: the matrix is not square");
  if (tolerance < 0.0) tolerance = defaultTolerance(A);
  std::iota(pivot, pivot + n, 0);
  for (int j = 0; j < n; ++j) {
    int q = j;
    A.diagonal().tail(n - j).maxCoeff(&q);
    q += j;
    if (!(A(q, q) > tolerance)) return j;  // also stops on NaN
    if (q != j) {
      // Swap rows and columns j and q of the symmetric matrix in its lower
      // triangle: L's rows left of j, the diagonal, the strip between, below q.
      A.row(j).head(j).swap(A.row(q).head(j));
      std::swap(A(j, j), A(q, q));
      for (int i = j + 1; i < q; ++i) std::swap(A(i, j), A(q, i));
      A.col(j).tail(n - q - 1).swap(A.col(q).tail(n - q - 1));
      std::swap(pivot[j], pivot[q]);
    }
    const double l_jj = std::sqrt(A(j, j));
    A(j, j) = l_jj;
    const int below = n - j - 1;
    A.col(j).tail(below) /= l_jj;
    A.bottomRightCorner(below, below).selfadjointView<Eigen::Lower>().rankUpdate(A.col(j).tail(below), -1.0);
  }
  return n;
}

}  // namespace skidvio
