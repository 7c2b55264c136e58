#include <catch2/catch.hpp>

#include <Eigen/SVD>

#include <random>

#include "core/so3.h"
#include "frontend/five_point_solver.h"

using namespace skidvio;

TEST_CASE("fivePointEssential: the true essential matrix is among the solutions, each one essential", "[frontend]") {
  std::mt19937 rng(17u);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), depth(2.0, 12.0);
  int found = 0;
  const int trials = 200;
  for (int trial = 0; trial < trials; ++trial) {
    // Camera 2 in camera 1: a rotation of up to ~10 deg and a translation of up to 0.5 m.
    const Mat3 R_C2_C1 = Exp(Vec3(unit(rng), unit(rng), unit(rng)) * 0.1);
    const Vec3 p_C2_C1 = Vec3(unit(rng), unit(rng), unit(rng)) * 0.5;
    std::array<Vec2, 5> a, b;
    for (int k = 0; k < 5; ++k) {
      const double z = depth(rng);
      const Vec3 p_C1(unit(rng) * 0.8 * z, unit(rng) * 0.6 * z, z);
      const Vec3 p_C2 = R_C2_C1 * p_C1 + p_C2_C1;
      a[static_cast<std::size_t>(k)] = p_C1.head<2>() / p_C1.z();
      b[static_cast<std::size_t>(k)] = p_C2.head<2>() / p_C2.z();
    }
    Mat3 E_true = skew(p_C2_C1) * R_C2_C1;  // b^T E a = 0
    E_true /= E_true.norm();
    std::array<Mat3, 10> E;
    const int n = fivePointEssential(a, b, E);
    REQUIRE(n <= 10);
    double best = 1.0;
    for (int i = 0; i < n; ++i) {
      const Mat3& Ei = E[static_cast<std::size_t>(i)];
      CHECK(Ei.norm() == Approx(1.0));
      for (int k = 0; k < 5; ++k) {
        const Vec3 x1(a[k].x(), a[k].y(), 1.0), x2(b[k].x(), b[k].y(), 1.0);
        CHECK(std::abs(x2.dot(Ei * x1)) < 1e-9);
      }
      // Essential: singular values (s, s, 0).
      const Vec3 sigma = Eigen::JacobiSVD<Mat3>(Ei).singularValues();
      CHECK(sigma(0) - sigma(1) < 1e-6 * sigma(0));
      CHECK(sigma(2) < 1e-6 * sigma(0));
      best = std::min(best, std::min((Ei - E_true).norm(), (Ei + E_true).norm()));
    }
    if (best < 1e-6) ++found;
  }
  // The eigenvalue of the true solution may come out as a complex pair when
  // two solutions nearly coincide; rarely.
  INFO("found in " << found << " of " << trials);
  CHECK(found >= trials - 2);
}

TEST_CASE("fivePointEssential: a degenerate sample gives no solution or finite ones", "[frontend]") {
  std::array<Vec2, 5> a, b;
  for (int k = 0; k < 5; ++k) a[static_cast<std::size_t>(k)] = b[static_cast<std::size_t>(k)] = Vec2(0.1, 0.2);
  std::array<Mat3, 10> E;
  const int n = fivePointEssential(a, b, E);
  for (int i = 0; i < n; ++i) CHECK(E[static_cast<std::size_t>(i)].allFinite());
}
