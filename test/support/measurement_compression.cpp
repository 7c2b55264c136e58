#include "support/measurement_compression.h"

#include <Eigen/QR>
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
  MatX H_r(m, d + 1);
  H_r.leftCols(d) = H;
  H_r.col(d) = r;
  compressStackedInPlace(H_r, &H, &r);
}

void compressStackedInPlace(Eigen::Ref<MatX> H_r, MatX* T, VecX* r_c) {
  const Eigen::Index d = H_r.cols() - 1;
  if (d < 1 || H_r.rows() <= d) {
    throw std::invalid_argument("compressStackedInPlace: [H r] is " + std::to_string(H_r.rows()) + "x" +
                                std::to_string(H_r.cols()) + ", needs more rows than H has columns");
  }
  // One blocked Householder QR: Q^T [H r] = [T Q1^T r; 0 rho; 0 0], so T and
  // Q1^T r come out of the same factorization (Q is never applied afterwards).
  const Eigen::HouseholderQR<Eigen::Ref<MatX>> qr(H_r);  // factorizes H_r in place
  *T = H_r.topLeftCorner(d, d).triangularView<Eigen::Upper>();  // exact zeros below the diagonal
  *r_c = H_r.col(d).head(d);
}

}  // namespace skidvio
