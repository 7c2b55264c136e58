#pragma once
#include <Eigen/Cholesky>
/// Chi-square quantiles and the Mahalanobis gate of the MSCKF update
/// (DESIGN.md section 8; docs/msckf_update.md).
///
/// The quantiles are computed, not tabulated by hand: Wilson-Hilferty start,
/// then safeguarded Newton on the regularized lower incomplete gamma function
/// P(k/2, x/2) = probability (series for x < a + 1, Lentz continued fraction
/// otherwise). Accuracy: |P(k/2, x/2) - probability| < 1e-12 for dof 1..1000,
/// i.e. a relative error of the threshold below ~1e-11 (tested against
/// closed forms for dof 1 and 2 and published values for dof 10 and 100).
#include "core/types.h"

namespace skidvio {

/// Regularized lower incomplete gamma P(a, x) = gamma(a, x) / Gamma(a), a > 0, x >= 0.
/// Throws std::invalid_argument outside that domain.
double regularizedLowerGamma(double a, double x);

/// The x with P(chi^2_dof <= x) = probability, for dof >= 1 and 0 < probability < 1.
/// Throws std::invalid_argument outside that domain.
double chiSquareQuantile(int dof, double probability);

/// The 95% quantiles for dof 1..kMax, computed once at construction; thresholds
/// beyond kMax are computed on demand. Owned by the updater (no global table).
class ChiSquareTable {
 public:
  static constexpr int kMaxDof = 500;

  explicit ChiSquareTable(double probability = 0.95);

  /// The quantile for `dof` >= 1 (throws std::invalid_argument for dof < 1).
  double threshold(int dof) const;
  double probability() const { return probability_; }

 private:
  double probability_;
  VecX table_;  // table_(dof - 1)
};

/// Outcome of the gate on one residual.
struct ChiSquareTest {
  double mahalanobis_squared = 0.0;  ///< r^T S^-1 r (0 when S is not positive definite).
  double threshold = 0.0;            ///< multiplier * chi^2 quantile for dof = r.size().
  bool covariance_ok = false;        ///< False when S is not positive definite (Cholesky failed).
  bool passed = false;               ///< covariance_ok && mahalanobis_squared <= threshold.
};

/// r^T S^-1 r <= multiplier * threshold(r.size()), with S = H P H^T + R the
/// residual covariance, solved through a Cholesky factorization (never an
/// inverse). A non-positive-definite S fails the gate and is reported.
/// Throws std::invalid_argument when S is not r.size() square or r is empty.
/// Work of chiSquareTest, kept by a caller that gates every keyframe with
/// the same size, so that the test does not allocate (no meaning between calls).
struct ChiSquareWork {
  Eigen::LLT<MatX> llt;
  VecX w;
};

ChiSquareTest chiSquareTest(const Eigen::Ref<const VecX>& r, const MatX& S, const ChiSquareTable& table,
                            double multiplier = 1.0, ChiSquareWork* work = nullptr);

/// The 95% gate with multiplier 1. Builds its table on first use (a function-local
/// constant, thread-safe); the updater should own a ChiSquareTable and use chiSquareTest.
bool passesChiSquare(const VecX& r, const MatX& S);

}  // namespace skidvio
