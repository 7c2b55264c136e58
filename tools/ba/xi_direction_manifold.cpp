#include "tools/ba/xi_direction_manifold.h"

namespace skidvio::ba {

Vec5 XiDirectionManifold::direction() { return (Vec5() << 0.0, 0.5, -0.5, 0.0, 0.0).finished(); }

bool XiDirectionManifold::Plus(const double* x, const double* delta, double* x_plus_delta) const {
  Eigen::Map<Vec5>{x_plus_delta} = Eigen::Map<const Vec5>(x) + direction() * delta[0];
  return true;
}

bool XiDirectionManifold::PlusJacobian(const double* /*x*/, double* jacobian) const {
  Eigen::Map<Vec5>{jacobian} = direction();
  return true;
}

bool XiDirectionManifold::Minus(const double* y, const double* x, double* y_minus_x) const {
  const Vec5 d = direction();
  y_minus_x[0] = d.dot(Eigen::Map<const Vec5>(y) - Eigen::Map<const Vec5>(x)) / d.squaredNorm();
  return true;
}

bool XiDirectionManifold::MinusJacobian(const double* /*x*/, double* jacobian) const {
  const Vec5 d = direction();
  Eigen::Map<Vec5>{jacobian} = d / d.squaredNorm();
  return true;
}

}  // namespace skidvio::ba
