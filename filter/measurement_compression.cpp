#include "filter/measurement_compression.h"

#include <Eigen/Jacobi>
#include <stdexcept>
#include <string>

namespace skidvio {

void compressMeasurementInPlace(MatX& H, VecX& r) {
  const Eigen::Index m = H.rows();
  const Eigen::Index d = H.cols();
  if (r.size() != m) {
    throw std::invalid_argument("compressMeasurementInPlace: H has " + std::to_string(m) + " rows but r has " +
                                std::to_string(r.size()));
  }
  if (m <= d) return;  // nothing to gain
  Eigen::JacobiRotation<double> G;
  for (Eigen::Index j = 0; j < d; ++j) {
    for (Eigen::Index i = m - 1; i > j; --i) {
      if (H(i, j) == 0.0) continue;
      G.makeGivens(H(i - 1, j), H(i, j));
      // Columns left of j are zero in rows i-1 and i (both below the diagonal of column j-1).
      H.block(i - 1, j, 2, d - j).applyOnTheLeft(0, 1, G.adjoint());
      H(i, j) = 0.0;  // exactly, not rounding: later rotations skip it
      r.applyOnTheLeft(i - 1, i, G.adjoint());
    }
  }
  H = H.topRows(d).eval();
  r = r.head(d).eval();
}

}  // namespace skidvio
