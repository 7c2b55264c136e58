#include "filter/nullspace_projection.h"

#include <Eigen/Jacobi>
#include <stdexcept>
#include <string>

namespace skidvio {

void nullspaceProjectInPlace(MatX& H_f, MatX& H_x, VecX& r) {
  const Eigen::Index m = H_f.rows();
  const Eigen::Index c = H_f.cols();
  if (H_x.rows() != m || r.size() != m) {
    throw std::invalid_argument("nullspaceProjectInPlace: H_f has " + std::to_string(m) + " rows, H_x " +
                                std::to_string(H_x.rows()) + ", r " + std::to_string(r.size()));
  }
  if (m <= c) {
    throw std::invalid_argument("nullspaceProjectInPlace: " + std::to_string(m) + " rows leave no nullspace for " +
                                std::to_string(c) + " feature columns");
  }
  // Column by column, zero H_f below the diagonal from the bottom up: a rotation
  // of rows (i-1, i) zeroes H_f(i, j). Columns left of j are already zero in both rows.
  Eigen::JacobiRotation<double> G;
  for (Eigen::Index j = 0; j < c; ++j) {
    for (Eigen::Index i = m - 1; i > j; --i) {
      if (H_f(i, j) == 0.0) continue;
      G.makeGivens(H_f(i - 1, j), H_f(i, j));
      H_f.block(i - 1, j, 2, c - j).applyOnTheLeft(0, 1, G.adjoint());
      H_f(i, j) = 0.0;  // exactly, not rounding: later rotations skip it
      H_x.applyOnTheLeft(i - 1, i, G.adjoint());
      r.applyOnTheLeft(i - 1, i, G.adjoint());
    }
  }
  // Rows c..m-1 of Q^T are N^T.
  H_x = H_x.bottomRows(m - c).eval();
  r = r.tail(m - c).eval();
}

}  // namespace skidvio
