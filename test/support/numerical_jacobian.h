#pragma once
/// Central-difference Jacobians for testing analytic ones (after Basalt's
/// test_jacobian and GTSAM's numericalDerivative).
///
/// The caller supplies f(delta) = boxminus(g(x [+] delta), g(x)): the function
/// around the linearization point, perturbed in the input's tangent space and
/// measured in the output's tangent space. That one form serves vectors,
/// rotations and poses alike.
#include <catch2/catch.hpp>

#include <functional>
#include <sstream>
#include <string>

#include "core/types.h"

namespace skidvio::test {

/// J(:, i) = (f(h e_i) - f(-h e_i)) / (2 h).
inline MatX numericalJacobian(const std::function<VecX(const VecX&)>& f_of_delta, int input_dim,
                              double h = 1e-6) {
  const VecX f0 = f_of_delta(VecX::Zero(input_dim));
  MatX J(f0.size(), input_dim);
  for (int i = 0; i < input_dim; ++i) {
    VecX d = VecX::Zero(input_dim);
    d(i) = h;
    const VecX f_plus = f_of_delta(d);
    d(i) = -h;
    const VecX f_minus = f_of_delta(d);
    J.col(i) = (f_plus - f_minus) / (2.0 * h);
  }
  return J;
}

/// Checks |analytic - numeric| <= abs_tol + rel_tol * max|numeric| element-wise,
/// and prints both matrices when it fails.
inline void requireJacobianNear(const MatX& analytic, const MatX& numeric, double abs_tol = 1e-6,
                                double rel_tol = 1e-6, const std::string& what = "Jacobian") {
  REQUIRE(analytic.rows() == numeric.rows());
  REQUIRE(analytic.cols() == numeric.cols());
  const double scale = numeric.cwiseAbs().maxCoeff();
  const double err = (analytic - numeric).cwiseAbs().maxCoeff();
  std::ostringstream msg;
  msg << what << ": max error " << err << " (tolerance " << abs_tol + rel_tol * scale << ")\nanalytic:\n"
      << analytic << "\nnumeric:\n"
      << numeric;
  INFO(msg.str());
  CHECK(err <= abs_tol + rel_tol * scale);
}

}  // namespace skidvio::test
