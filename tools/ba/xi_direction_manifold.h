#pragma once
/// The manifold of xi in the ordinary-b mode (filter/estimator_options.h
/// KinematicsMode::kOrdinaryB): differential drive with only the track width
/// b estimated, xi = [0, b/2, -b/2, 1, 1], so xi moves along one direction:
///   xi [+] db = xi + [0, 1/2, -1/2, 0, 0] db   (db in m).
#include <ceres/manifold.h>

#include "core/types.h"

namespace skidvio::ba {

class XiDirectionManifold : public ceres::Manifold {
 public:
  int AmbientSize() const override { return 5; }
  int TangentSize() const override { return 1; }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override;
  bool PlusJacobian(const double* x, double* jacobian) const override;
  bool Minus(const double* y, const double* x, double* y_minus_x) const override;
  bool MinusJacobian(const double* x, double* jacobian) const override;
  /// [0, 1/2, -1/2, 0, 0].
  static Vec5 direction();
};

}  // namespace skidvio::ba
