#include "support/nullspace_projection.h"

#include <stdexcept>
#include <string>

#include "support/givens_triangularization.h"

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
  // Q^T H_f = [R_f; 0]; the same rotations take H_x and r along.
  givensTriangularizeInPlace(H_f, &H_x, r);
  // Rows c..m-1 of Q^T are N^T.
  H_x = H_x.bottomRows(m - c).eval();
  r = r.tail(m - c).eval();
}

}  // namespace skidvio
