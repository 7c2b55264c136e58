#include "filter/measurement_compression.h"

#include <stdexcept>
#include <string>

#include "filter/givens_triangularization.h"

namespace skidvio {

void compressMeasurementInPlace(MatX& H, VecX& r) {
  const Eigen::Index m = H.rows();
  const Eigen::Index d = H.cols();
  if (r.size() != m) {
    throw std::invalid_argument("compressMeasurementInPlace: H has " + std::to_string(m) + " rows but r has " +
                                std::to_string(r.size()));
  }
  if (m <= d) return;  // nothing to gain
  givensTriangularizeInPlace(H, nullptr, r);
  H = H.topRows(d).eval();
  r = r.head(d).eval();
}

}  // namespace skidvio
