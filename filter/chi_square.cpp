#include "filter/chi_square.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace skidvio {
namespace {

constexpr double kEpsilon = 1e-16;
constexpr int kMaxTerms = 100000;
constexpr double kTiny = 1e-300;

/// log(x^a e^-x / Gamma(a)): the common prefactor of both expansions.
double logPrefactor(double a, double x) { return a * std::log(x) - x - std::lgamma(a); }

/// P(a, x) by its power series, for x < a + 1:
/// P = x^a e^-x / Gamma(a) * sum_n x^n / (a (a+1) ... (a+n)).
double lowerGammaSeries(double a, double x) {
  double term = 1.0 / a;
  double sum = term;
  double denom = a;
  for (int n = 0; n < kMaxTerms; ++n) {
    denom += 1.0;
    term *= x / denom;
    sum += term;
    if (std::abs(term) < std::abs(sum) * kEpsilon) break;
  }
  return sum * std::exp(logPrefactor(a, x));
}

/// Q(a, x) = 1 - P(a, x) by its continued fraction (modified Lentz), for x >= a + 1:
/// Q = x^a e^-x / Gamma(a) * 1 / (x + 1 - a - 1 (1 - a) / (x + 3 - a - 2 (2 - a) / (x + 5 - a - ...))).
double upperGammaContinuedFraction(double a, double x) {
  double b = x + 1.0 - a;
  double c = 1.0 / kTiny;
  double d = 1.0 / b;
  double h = d;
  for (int i = 1; i < kMaxTerms; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < kEpsilon) break;
  }
  return std::exp(logPrefactor(a, x)) * h;
}

/// Chi-square density of `dof` at x > 0.
double chiSquareDensity(double k, double x) {
  const double half_k = 0.5 * k;
  return std::exp((half_k - 1.0) * std::log(x) - 0.5 * x - half_k * std::log(2.0) - std::lgamma(half_k));
}

/// Standard normal quantile by bisection on erfc (only for the Wilson-Hilferty start).
double normalQuantile(double p) {
  double lo = -40.0, hi = 40.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p) lo = mid; else hi = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

double regularizedLowerGamma(double a, double x) {
  if (!(a > 0.0) || !(x >= 0.0) || !std::isfinite(a)) {
    throw std::invalid_argument("regularizedLowerGamma: needs a > 0 and x >= 0");
  }
  if (x == 0.0) return 0.0;
  if (std::isinf(x)) return 1.0;
  if (x < a + 1.0) return lowerGammaSeries(a, x);
  return 1.0 - upperGammaContinuedFraction(a, x);
}

double chiSquareQuantile(int dof, double probability) {
  if (dof < 1) throw std::invalid_argument("chiSquareQuantile: dof " + std::to_string(dof) + " < 1");
  if (!(probability > 0.0 && probability < 1.0)) {
    throw std::invalid_argument("chiSquareQuantile: probability must be in (0, 1)");
  }
  const double k = dof;
  const double a = 0.5 * k;
  // Wilson-Hilferty: (X/k)^(1/3) is nearly normal with mean 1 - 2/(9k), variance 2/(9k).
  const double z = normalQuantile(probability);
  const double v = 2.0 / (9.0 * k);
  double x = k * std::pow(std::max(1.0 - v + z * std::sqrt(v), 1e-3), 3.0);

  // Bracket the root of f(x) = P(k/2, x/2) - probability.
  double lo = 0.0, hi = std::max(2.0 * x, 1.0);
  while (regularizedLowerGamma(a, 0.5 * hi) < probability) hi *= 2.0;
  if (!(x > lo && x < hi)) x = 0.5 * (lo + hi);

  // Safeguarded Newton: f'(x) is the chi-square density.
  for (int iter = 0; iter < 200; ++iter) {
    const double f = regularizedLowerGamma(a, 0.5 * x) - probability;
    if (f == 0.0) return x;
    if (f < 0.0) lo = x; else hi = x;
    double x_next = x - f / chiSquareDensity(k, x);
    if (!(x_next > lo && x_next < hi)) x_next = 0.5 * (lo + hi);
    const double step = std::abs(x_next - x);
    x = x_next;
    if (step <= 1e-15 * x || hi - lo <= 1e-15 * x) break;
  }
  return x;
}

ChiSquareTable::ChiSquareTable(double probability) : probability_(probability), table_(kMaxDof) {
  for (int dof = 1; dof <= kMaxDof; ++dof) table_(dof - 1) = chiSquareQuantile(dof, probability);
}

double ChiSquareTable::threshold(int dof) const {
  if (dof < 1) throw std::invalid_argument("ChiSquareTable: dof " + std::to_string(dof) + " < 1");
  if (dof <= kMaxDof) return table_(dof - 1);
  return chiSquareQuantile(dof, probability_);
}

ChiSquareTest chiSquareTest(const Eigen::Ref<const VecX>& r, const MatX& S, const ChiSquareTable& table,
                            double multiplier, ChiSquareWork* work) {
  if (r.size() == 0) throw std::invalid_argument("chiSquareTest: empty residual");
  if (S.rows() != r.size() || S.cols() != r.size()) {
    throw std::invalid_argument("chiSquareTest: S is " + std::to_string(S.rows()) + "x" + std::to_string(S.cols()) +
                                " for a residual of size " + std::to_string(r.size()));
  }
  ChiSquareTest test;
  test.threshold = multiplier * table.threshold(static_cast<int>(r.size()));
  ChiSquareWork local;
  ChiSquareWork& work_used = work != nullptr ? *work : local;
  Eigen::LLT<MatX>& llt = work_used.llt;
  llt.compute(S);
  if (llt.info() != Eigen::Success) return test;
  // r^T S^-1 r = |L^-1 r|^2 with S = L L^T.
  VecX& w = work_used.w;
  w = llt.matrixL().solve(r);
  test.mahalanobis_squared = w.squaredNorm();
  test.covariance_ok = std::isfinite(test.mahalanobis_squared);
  test.passed = test.covariance_ok && test.mahalanobis_squared <= test.threshold;
  return test;
}

bool passesChiSquare(const VecX& r, const MatX& S) {
  static const ChiSquareTable table(0.95);
  return chiSquareTest(r, S, table).passed;
}

}  // namespace skidvio
