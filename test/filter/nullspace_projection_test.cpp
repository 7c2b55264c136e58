#include <catch2/catch.hpp>

#include <Eigen/QR>
#include <random>

#include "filter/msckf_feature_jacobian.h"
#include "support/nullspace_projection.h"
#include "msckf_test_scene.h"

using namespace skidvio;

namespace {

/// A feature's Jacobians from a random window of n clones with noisy observations.
FeatureJacobian randomFeature(std::mt19937& rng, int n) {
  const Pose T_I_C = test::forwardCameraExtrinsics();
  const auto T_G_I = test::cloneWindow(rng, n, 0.3);
  const Vec3 p_G_f = test::visiblePoint(rng, T_G_I, T_I_C, 1.0, 8.0);
  FeatureJacobian J;
  REQUIRE(computeFeatureJacobian(test::observe(T_G_I, T_I_C, p_G_f, &rng, 0.0025), T_I_C, p_G_f, &J));
  return J;
}

/// N^T of the projection, read off by projecting the identity.
MatX projectionRows(const MatX& H_f) {
  MatX H_f_copy = H_f;
  MatX I = MatX::Identity(H_f.rows(), H_f.rows());
  VecX r = VecX::Zero(H_f.rows());
  nullspaceProjectInPlace(H_f_copy, I, r);
  return I;
}

}  // namespace

TEST_CASE("nullspace projection removes the feature and keeps the rest orthonormal", "[msckf]") {
  std::mt19937 rng(41);
  for (int n : {2, 3, 6, 11}) {
    const FeatureJacobian J = randomFeature(rng, n);
    const int m = 2 * n;
    MatX H_f = J.H_f, H_x = J.denseHx();
    VecX r = J.r;
    nullspaceProjectInPlace(H_f, H_x, r);
    REQUIRE(H_x.rows() == m - 3);
    REQUIRE(H_x.cols() == 6 * n);
    REQUIRE(r.size() == m - 3);

    // H_f itself is rotated into [R_f; 0]: upper triangular, full rank, zero below.
    const double scale = J.H_f.norm();
    CHECK(H_f.bottomRows(m - 3).cwiseAbs().maxCoeff() < 1e-13 * scale);
    for (int i = 0; i < 3; ++i) {
      CHECK(std::abs(H_f(i, i)) > 1e-3 * scale);
      for (int j = 0; j < i; ++j) CHECK(std::abs(H_f(i, j)) < 1e-13 * scale);
    }

    const MatX Nt = projectionRows(J.H_f);
    CHECK((Nt * Nt.transpose() - MatX::Identity(m - 3, m - 3)).cwiseAbs().maxCoeff() < 1e-13);  // N^T N = I
    CHECK((Nt * J.H_f).cwiseAbs().maxCoeff() < 1e-13 * scale);                                // N^T H_f = 0
    CHECK((Nt * J.denseHx() - H_x).cwiseAbs().maxCoeff() < 1e-12 * J.H_x.norm());
    CHECK((Nt * J.r - r).cwiseAbs().maxCoeff() < 1e-14);
  }
}

TEST_CASE("nullspace projection agrees with an explicit full-QR nullspace", "[msckf]") {
  std::mt19937 rng(43);
  const int n = 7, m = 2 * n;
  const FeatureJacobian J = randomFeature(rng, n);
  const Eigen::HouseholderQR<MatX> qr(J.H_f);
  const MatX Q = qr.householderQ() * MatX::Identity(m, m);
  const MatX N_qr = Q.rightCols(m - 3);
  CHECK((N_qr.transpose() * J.H_f).cwiseAbs().maxCoeff() < 1e-12);

  const MatX Nt = projectionRows(J.H_f);
  // Both bases span the same space: the projectors N N^T are equal ...
  CHECK((Nt.transpose() * Nt - N_qr * N_qr.transpose()).cwiseAbs().maxCoeff() < 1e-12);
  // ... so the information the update sees is the same.
  MatX H_f = J.H_f, H_x = J.denseHx();
  VecX r = J.r;
  nullspaceProjectInPlace(H_f, H_x, r);
  const MatX H_x_qr = N_qr.transpose() * J.denseHx();
  const VecX r_qr = N_qr.transpose() * J.r;
  CHECK(r.norm() == Approx(r_qr.norm()).epsilon(1e-12));
  CHECK((H_x.transpose() * H_x - H_x_qr.transpose() * H_x_qr).cwiseAbs().maxCoeff() < 1e-10);
  CHECK((H_x.transpose() * r - H_x_qr.transpose() * r_qr).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("the projected residual does not depend on the feature parameterization", "[msckf]") {
  std::mt19937 rng(47);
  const FeatureJacobian J = randomFeature(rng, 6);
  // Another parameterization of the same point (e.g. anchored inverse depth)
  // changes H_f to H_f A for an invertible A; its column space is the same.
  Mat3 A;
  A << 2.0, 0.3, -0.5,
       0.1, -1.5, 0.2,
       0.4, 0.7, 3.0;
  MatX H_f1 = J.H_f, H_x1 = J.denseHx(), H_f2 = J.H_f * A, H_x2 = H_x1;
  VecX r1 = J.r, r2 = J.r;
  nullspaceProjectInPlace(H_f1, H_x1, r1);
  nullspaceProjectInPlace(H_f2, H_x2, r2);
  CHECK(r1.norm() == Approx(r2.norm()).epsilon(1e-12));
  CHECK((H_x1.transpose() * H_x1 - H_x2.transpose() * H_x2).cwiseAbs().maxCoeff() < 1e-10);
  CHECK((H_x1.transpose() * r1 - H_x2.transpose() * r2).cwiseAbs().maxCoeff() < 1e-12);
  // Sanity: the projection is not trivially preserving everything.
  CHECK(r1.norm() < J.r.norm());
}

TEST_CASE("nullspace projection rejects inconsistent sizes", "[msckf]") {
  MatX H_f = MatX::Random(6, 3), H_x = MatX::Random(5, 12);
  VecX r = VecX::Random(6);
  CHECK_THROWS_AS(nullspaceProjectInPlace(H_f, H_x, r), std::invalid_argument);
  MatX H_f3 = MatX::Random(3, 3), H_x3 = MatX::Random(3, 6);
  VecX r3 = VecX::Random(3);
  CHECK_THROWS_AS(nullspaceProjectInPlace(H_f3, H_x3, r3), std::invalid_argument);
}
