#pragma once
/// Matrices of independent standard normal entries for the tests, filled row
/// by row (a fresh distribution per call, so a test's draws do not depend on
/// what it drew before from another distribution).
#include <random>

#include "core/types.h"

namespace skidvio::test {

inline MatX randomNormalMatrix(int rows, int cols, std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  MatX A(rows, cols);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) A(i, j) = g(rng);
  return A;
}

}  // namespace skidvio::test
