#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "filter/chi_square.h"

using namespace skidvio;

TEST_CASE("regularized incomplete gamma matches closed forms on both branches", "[msckf]") {
  for (double x : {1e-6, 0.1, 0.9, 1.9, 2.5, 10.0, 40.0}) {
    INFO("x = " << x);
    CHECK(regularizedLowerGamma(1.0, x) == Approx(-std::expm1(-x)).epsilon(1e-13));        // 1 - e^-x
    CHECK(regularizedLowerGamma(0.5, x) == Approx(std::erf(std::sqrt(x))).epsilon(1e-13));  // erf(sqrt(x))
    // (the reference cancels badly near 0, hence the margin)
    CHECK(regularizedLowerGamma(2.0, x) == Approx(1.0 - std::exp(-x) * (1.0 + x)).epsilon(1e-11).margin(1e-15));
  }
  CHECK(regularizedLowerGamma(3.0, 0.0) == 0.0);
  CHECK_THROWS_AS(regularizedLowerGamma(0.0, 1.0), std::invalid_argument);
  CHECK_THROWS_AS(regularizedLowerGamma(1.0, -1.0), std::invalid_argument);
}

TEST_CASE("95% chi-square thresholds match known values", "[msckf]") {
  const ChiSquareTable table;
  // Published table values.
  CHECK(table.threshold(1) == Approx(3.841).margin(1e-3));
  CHECK(table.threshold(2) == Approx(5.991).margin(1e-3));
  CHECK(table.threshold(10) == Approx(18.307).margin(1e-3));
  CHECK(table.threshold(100) == Approx(124.342).margin(1e-3));
  // Closed forms, far more precisely: dof 1 is z_0.975^2, dof 2 is -2 ln(0.05).
  CHECK(table.threshold(1) == Approx(1.959963984540054 * 1.959963984540054).epsilon(1e-12));
  CHECK(table.threshold(2) == Approx(-2.0 * std::log(0.05)).epsilon(1e-12));
  // Another probability: 99%, dof 1 is z_0.995^2, dof 2 is -2 ln(0.01).
  CHECK(chiSquareQuantile(1, 0.99) == Approx(2.5758293035489004 * 2.5758293035489004).epsilon(1e-12));
  CHECK(chiSquareQuantile(2, 0.99) == Approx(-2.0 * std::log(0.01)).epsilon(1e-12));
  CHECK_THROWS_AS(table.threshold(0), std::invalid_argument);
  CHECK_THROWS_AS(chiSquareQuantile(3, 1.0), std::invalid_argument);
}

TEST_CASE("every tabulated threshold solves P(k/2, x/2) = 0.95", "[msckf]") {
  const ChiSquareTable table;
  double previous = 0.0;
  for (int dof = 1; dof <= ChiSquareTable::kMaxDof; ++dof) {
    const double x = table.threshold(dof);
    INFO("dof " << dof);
    CHECK(std::abs(regularizedLowerGamma(0.5 * dof, 0.5 * x) - 0.95) < 1e-12);
    CHECK(x > previous);
    previous = x;
  }
  // Beyond the table it is computed on demand, equally accurate.
  CHECK(std::abs(regularizedLowerGamma(400.0, 0.5 * table.threshold(800)) - 0.95) < 1e-12);
  CHECK(table.threshold(800) > previous);
}

TEST_CASE("chi-square gate solves with Cholesky and rejects a bad covariance", "[msckf]") {
  std::mt19937 rng(61);
  std::normal_distribution<double> n(0.0, 1.0);
  const int dim = 5;
  MatX L = MatX::Zero(dim, dim);
  for (int i = 0; i < dim; ++i) {
    for (int j = 0; j <= i; ++j) L(i, j) = n(rng);
    L(i, i) = std::abs(L(i, i)) + 0.5;
  }
  const MatX S = L * L.transpose();
  VecX r(dim);
  for (int i = 0; i < dim; ++i) r(i) = n(rng);
  const ChiSquareTable table;

  const ChiSquareTest t = chiSquareTest(r, S, table);
  CHECK(t.covariance_ok);
  CHECK(t.mahalanobis_squared == Approx(r.dot(S.inverse() * r)).epsilon(1e-10));  // inverse only in the test
  CHECK(t.threshold == Approx(table.threshold(dim)));

  // Scale the residual to land just inside and just outside the gate.
  const double to_threshold = std::sqrt(table.threshold(dim) / t.mahalanobis_squared);
  CHECK(passesChiSquare(r * to_threshold * 0.999, S));
  CHECK_FALSE(passesChiSquare(r * to_threshold * 1.001, S));
  CHECK(chiSquareTest(r * to_threshold * 1.001, S, table, 2.0).passed);  // multiplier widens the gate

  MatX indefinite = S;
  indefinite(2, 2) = -1.0;
  const ChiSquareTest bad = chiSquareTest(r * 1e-3, indefinite, table);
  CHECK_FALSE(bad.covariance_ok);
  CHECK_FALSE(bad.passed);
  CHECK_THROWS_AS(chiSquareTest(r, MatX::Identity(dim + 1, dim + 1), table), std::invalid_argument);
}
