#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "core/pivoted_cholesky.h"
#include "support/random_matrix.h"

using namespace skidvio;

namespace {

MatX randomMatrix(int rows, int cols, std::mt19937& rng) { return test::randomNormalMatrix(rows, cols, rng); }

// F = Pi^T L from a factorized matrix (the first `rank` columns of its lower triangle).
MatX factorOf(const MatX& factorized, const std::vector<int>& pivot, int rank) {
  const int n = static_cast<int>(factorized.rows());
  MatX F = MatX::Zero(n, rank);
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < rank && c <= i; ++c) F(pivot[i], c) = factorized(i, c);
  return F;
}

}  // namespace

TEST_CASE("pivoted Cholesky reproduces a positive definite matrix and pivots the largest diagonal first",
          "[pivoted_cholesky]") {
  std::mt19937 rng(11);
  const MatX B = randomMatrix(8, 8, rng);
  MatX A = B * B.transpose() + MatX::Identity(8, 8);
  A(5, 5) += 100.0;  // the first pivot
  MatX work = A;
  work.triangularView<Eigen::StrictlyUpper>().setConstant(-7.0);  // only the lower triangle is read
  std::vector<int> pivot(8);
  const int rank = PivotedCholesky::factorizeInPlace(work, pivot.data());
  REQUIRE(rank == 8);
  CHECK(pivot[0] == 5);
  const MatX F = factorOf(work, pivot, rank);
  CHECK((F * F.transpose() - A).cwiseAbs().maxCoeff() < 1e-12 * A.cwiseAbs().maxCoeff());
  // The pivots (L's diagonal) do not increase.
  for (int i = 1; i < rank; ++i) CHECK(work(i, i) <= work(i - 1, i - 1) + 1e-12);
}

TEST_CASE("pivoted Cholesky reveals the rank of a semidefinite matrix", "[pivoted_cholesky]") {
  std::mt19937 rng(12);
  // Rank 4 in 10 dimensions, with an exactly zero row and column (a block no row observes).
  MatX G = randomMatrix(10, 4, rng);
  G.row(7).setZero();
  const MatX A = G * G.transpose() * 1e6;
  MatX work = A;
  std::vector<int> pivot(10);
  const int rank = PivotedCholesky::factorizeInPlace(work, pivot.data());
  CHECK(rank == 4);
  const MatX F = factorOf(work, pivot, rank);
  CHECK((F * F.transpose() - A).cwiseAbs().maxCoeff() < 1e-9 * A.cwiseAbs().maxCoeff());
  MatX zero = MatX::Zero(3, 3);
  CHECK(PivotedCholesky::factorizeInPlace(zero, pivot.data()) == 0);
}

TEST_CASE("pivoted Cholesky stops at a negative or non-finite pivot", "[pivoted_cholesky]") {
  std::vector<int> pivot(3);
  MatX A = MatX::Identity(3, 3);
  A(1, 1) = -4.0;
  MatX work = A;
  CHECK(PivotedCholesky::factorizeInPlace(work, pivot.data()) == 2);
  CHECK(work(2, 2) == -4.0);  // what is left: the caller sees the negative diagonal
  A(1, 1) = std::nan("");
  work = A;
  CHECK(PivotedCholesky::factorizeInPlace(work, pivot.data()) < 3);
  MatX not_square = MatX::Identity(2, 3);
  CHECK_THROWS_AS(PivotedCholesky::factorizeInPlace(not_square, pivot.data()), std::invalid_argument);
}
