#include <catch2/catch.hpp>

#include <random>

#include "support/measurement_compression.h"
#include "filter/msckf_feature_jacobian.h"
#include "support/nullspace_projection.h"
#include "msckf_test_scene.h"

using namespace skidvio;

namespace {

/// Stacked nullspace-projected measurements of several features over a window
/// of `clones` clones, each feature seen by a random contiguous run of clones.
void stackedMeasurement(std::mt19937& rng, int clones, int features, MatX* H, VecX* r) {
  const Pose T_I_C = test::forwardCameraExtrinsics();
  const auto window = test::cloneWindow(rng, clones, 0.3);
  std::uniform_int_distribution<int> first(0, clones - 3);
  std::vector<MatX> blocks;
  std::vector<VecX> residuals;
  int rows = 0;
  for (int f = 0; f < features; ++f) {
    const int k0 = first(rng);
    std::uniform_int_distribution<int> last(k0 + 1, clones - 1);
    const int k1 = last(rng);
    const std::vector<Pose> seen(window.begin() + k0, window.begin() + k1 + 1);
    const Vec3 p_G_f = test::visiblePoint(rng, seen, T_I_C, 1.0, 8.0);
    FeatureJacobian J;
    REQUIRE(computeFeatureJacobian(test::observe(seen, T_I_C, p_G_f, &rng, 0.0025), T_I_C, p_G_f, &J));
    MatX H_f = J.H_f, H_x = J.denseHx();
    VecX r = J.r;
    nullspaceProjectInPlace(H_f, H_x, r);
    MatX H_window = MatX::Zero(H_x.rows(), 6 * clones);
    H_window.middleCols(6 * k0, H_x.cols()) = H_x;
    rows += static_cast<int>(H_x.rows());
    blocks.push_back(H_window);
    residuals.push_back(r);
  }
  H->setZero(rows, 6 * clones);
  r->resize(rows);
  int row = 0;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    H->middleRows(row, blocks[i].rows()) = blocks[i];
    r->segment(row, residuals[i].size()) = residuals[i];
    row += static_cast<int>(blocks[i].rows());
  }
}

}  // namespace

TEST_CASE("QR compression preserves the information of a tall measurement", "[msckf]") {
  std::mt19937 rng(51);
  MatX H;
  VecX r;
  stackedMeasurement(rng, 11, 30, &H, &r);
  REQUIRE(H.rows() > H.cols());
  const MatX info = H.transpose() * H;
  const VecX info_r = H.transpose() * r;

  MatX H_c = H;
  VecX r_c = r;
  compressMeasurementInPlace(H_c, r_c);
  REQUIRE(H_c.rows() == H.cols());
  REQUIRE(H_c.cols() == H.cols());
  REQUIRE(r_c.size() == H.cols());
  const double scale = info.cwiseAbs().maxCoeff();
  CHECK((H_c.transpose() * H_c - info).cwiseAbs().maxCoeff() < 1e-12 * scale);
  CHECK((H_c.transpose() * r_c - info_r).cwiseAbs().maxCoeff() < 1e-12 * info_r.cwiseAbs().maxCoeff());
  for (Eigen::Index i = 0; i < H_c.rows(); ++i) {
    for (Eigen::Index j = 0; j < i; ++j) CHECK(H_c(i, j) == 0.0);  // upper triangular
  }
  CHECK(r_c.squaredNorm() <= r.squaredNorm() * (1.0 + 1e-12));
}

TEST_CASE("QR compression of a full-rank H drops exactly the least-squares residual", "[msckf]") {
  // (The stacked visual H above is rank deficient: global position and yaw are unobservable.)
  std::mt19937 rng(52);
  std::normal_distribution<double> n(0.0, 1.0);
  MatX H(40, 12);
  VecX r(40);
  for (Eigen::Index i = 0; i < H.rows(); ++i) {
    r(i) = n(rng);
    for (Eigen::Index j = 0; j < H.cols(); ++j) H(i, j) = (i % 3 == 0 && j > 6) ? 0.0 : n(rng);
  }
  MatX H_c = H;
  VecX r_c = r;
  compressMeasurementInPlace(H_c, r_c);
  CHECK((H_c.transpose() * H_c - H.transpose() * H).cwiseAbs().maxCoeff() < 1e-12 * H.squaredNorm());
  CHECK((H_c.transpose() * r_c - H.transpose() * r).norm() < 1e-12 * H.norm() * r.norm());
  // Same least-squares solution, and |r|^2 - |r_c|^2 is its residual.
  const VecX dx = H.householderQr().solve(r);
  CHECK((H_c.triangularView<Eigen::Upper>().solve(r_c) - dx).norm() < 1e-10 * dx.norm());
  CHECK(r.squaredNorm() - r_c.squaredNorm() == Approx((r - H * dx).squaredNorm()).epsilon(1e-10));
}

TEST_CASE("QR compression leaves a measurement with no more rows than columns alone", "[msckf]") {
  std::mt19937 rng(53);
  MatX H;
  VecX r;
  stackedMeasurement(rng, 11, 2, &H, &r);
  REQUIRE(H.rows() <= H.cols());
  MatX H_c = H;
  VecX r_c = r;
  compressMeasurementInPlace(H_c, r_c);
  CHECK(H_c == H);
  CHECK(r_c == r);
  VecX wrong = VecX::Zero(H.rows() + 1);
  CHECK_THROWS_AS(compressMeasurementInPlace(H_c, wrong), std::invalid_argument);
}
