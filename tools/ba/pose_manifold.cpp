#include "tools/ba/pose_manifold.h"

#include "tools/ba/ba_parameters.h"

namespace skidvio::ba {

bool PoseManifold::Plus(const double* x, const double* delta, double* x_plus_delta) const {
  poseToParams(boxplus(poseFromParams(x), Eigen::Map<const Vec6>(delta)), x_plus_delta);
  return true;
}

bool PoseManifold::PlusJacobian(const double* /*x*/, double* jacobian) const {
  Eigen::Map<Eigen::Matrix<double, 7, 6, Eigen::RowMajor>> J(jacobian);
  J.setZero();
  J.topRows<6>().setIdentity();
  return true;
}

bool PoseManifold::Minus(const double* y, const double* x, double* y_minus_x) const {
  Eigen::Map<Vec6>{y_minus_x} = boxminus(poseFromParams(y), poseFromParams(x));
  return true;
}

bool PoseManifold::MinusJacobian(const double* /*x*/, double* jacobian) const {
  Eigen::Map<Eigen::Matrix<double, 6, 7, Eigen::RowMajor>> J(jacobian);
  J.setZero();
  J.leftCols<6>().setIdentity();
  return true;
}

}  // namespace skidvio::ba
