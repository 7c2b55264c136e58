#pragma once
/// The Ceres manifold of a pose block (tools/ba/ba_parameters.h): SO(3) x R^3
/// with core/pose.h's right perturbation, (R, p) [+] [dtheta; dp] =
/// (R Exp(dtheta), p + dp), and Minus its inverse.
///
/// Every BA factor computes its Jacobian with respect to the tangent
/// [dtheta; dp] analytically and writes it into the first six of the seven
/// ambient columns (the seventh is zero). PlusJacobian is therefore [I6; 0]
/// and MinusJacobian [I6, 0], so that Ceres's product ambient Jacobian x
/// PlusJacobian is the tangent Jacobian (the convention of OKVIS and
/// VINS-Mono). The factors' tests check the tangent Jacobians against
/// central differences through Plus.
#include <ceres/manifold.h>

namespace skidvio::ba {

class PoseManifold : public ceres::Manifold {
 public:
  int AmbientSize() const override { return 7; }
  int TangentSize() const override { return 6; }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override;
  bool PlusJacobian(const double* x, double* jacobian) const override;
  bool Minus(const double* y, const double* x, double* y_minus_x) const override;
  bool MinusJacobian(const double* x, double* jacobian) const override;
};

}  // namespace skidvio::ba
