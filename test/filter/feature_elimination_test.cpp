#include <catch2/catch.hpp>

#include <algorithm>
#include <random>
#include <utility>

#include "filter/feature_elimination.h"
#include "filter/msckf_feature_jacobian.h"
#include "support/nullspace_projection.h"
#include "support/random_matrix.h"
#include "msckf_test_scene.h"

using namespace skidvio;

namespace {

/// A feature's Jacobians from a random window of n clones with noisy observations.
FeatureJacobian randomFeature(std::mt19937& rng, int n, double min_depth, double max_depth) {
  const Pose T_I_C = test::forwardCameraExtrinsics();
  const auto T_G_I = test::cloneWindow(rng, n, 0.3);
  // Far points have little parallax over a short window: ask only for what they can have.
  const double min_parallax = max_depth > 10.0 ? 0.004 : 0.03;
  const Vec3 p_G_f = test::visiblePoint(rng, T_G_I, T_I_C, min_depth, max_depth, min_parallax);
  FeatureJacobian J;
  REQUIRE(computeFeatureJacobian(test::observe(T_G_I, T_I_C, p_G_f, &rng, 0.0025), T_I_C, p_G_f, &J));
  return J;
}

/// The feature's H_x spread over a dim-column state: block k at columns[k]
/// (equal columns add up, as in a dense H).
MatX scatter(const FeatureJacobian& J, const std::vector<int>& columns, int dim) {
  const MatX H_x = J.denseHx();
  MatX H = MatX::Zero(H_x.rows(), dim);
  for (std::size_t k = 0; k < columns.size(); ++k) H.middleCols(columns[k], 6) += H_x.middleCols(6 * static_cast<long>(k), 6);
  return H;
}

/// The 6-column slots of a state of `clones` clones in random order: the
/// first n as a feature's clone columns are scattered, non-contiguous and out of order.
std::vector<int> shuffledSlots(std::mt19937& rng, int clones) {
  std::vector<int> slots(static_cast<std::size_t>(clones));
  for (std::size_t i = 0; i < slots.size(); ++i) slots[i] = 6 * static_cast<int>(i);
  std::shuffle(slots.begin(), slots.end(), rng);
  return slots;
}

MatX randomSpd(std::mt19937& rng, int n, double scale) {
  const MatX A = test::randomNormalMatrix(n, n, rng);
  return scale * (A * A.transpose() / n + 0.1 * MatX::Identity(n, n));
}

}  // namespace

TEST_CASE("feature elimination in normal-equation form equals the nullspace projection", "[msckf]") {
  std::mt19937 rng(71);
  // Near and far points (far: H_f close to rank 2), 2 to 11 observations.
  for (const auto& [min_depth, max_depth] : {std::pair{1.0, 8.0}, std::pair{30.0, 50.0}}) {
    for (const int n : {2, 3, 6, 11}) {
      const FeatureJacobian J = randomFeature(rng, n, min_depth, max_depth);
      const int dim = 6 * (n + 3);
      const std::vector<int> slots = shuffledSlots(rng, n + 3);
      const std::vector<int> columns(slots.begin(), slots.begin() + n);

      // Reference: project with Givens rotations, then form the normal equations densely.
      MatX H_f = J.H_f, H_o = scatter(J, columns, dim);
      VecX r_o = J.r;
      nullspaceProjectInPlace(H_f, H_o, r_o);
      const MatX Lambda_ref = H_o.transpose() * H_o;
      const VecX g_ref = H_o.transpose() * r_o;

      // Accumulated on top of earlier content, which must stay.
      const MatX prior = randomSpd(rng, dim, 1.0);
      const VecX g0 = VecX::Constant(dim, 0.5);
      MatX Lambda = prior;
      VecX g = g0;
      addEliminatedFeature(J, columns, &Lambda, &g);
      const MatX Lambda_full = Lambda.selfadjointView<Eigen::Lower>();
      const MatX prior_full = prior.selfadjointView<Eigen::Lower>();
      const double scale = Lambda_ref.cwiseAbs().maxCoeff();
      INFO("n = " << n << ", depth " << min_depth << ".." << max_depth);
      CHECK((Lambda_full - prior_full - Lambda_ref).cwiseAbs().maxCoeff() < 1e-12 * scale);
      CHECK((g - g0 - g_ref).cwiseAbs().maxCoeff() < 1e-12 * g_ref.cwiseAbs().maxCoeff() + 1e-15);
      // A feature changes only its own clones' blocks.
      for (int s = n; s < n + 3; ++s) {
        const int c = slots[static_cast<std::size_t>(s)];
        CHECK((Lambda_full.middleRows(c, 6) - prior_full.middleRows(c, 6)).cwiseAbs().maxCoeff() == 0.0);
        CHECK((g.segment(c, 6) - g0.segment(c, 6)).cwiseAbs().maxCoeff() == 0.0);
      }
      // Eliminating the feature matters: H_o^T H_o is far from H_x^T H_x.
      const MatX H = scatter(J, columns, dim);
      CHECK((H.transpose() * H - Lambda_ref).cwiseAbs().maxCoeff() > 1e-2 * scale);
    }
  }
}

TEST_CASE("feature elimination adds both cross terms when two observations share a clone", "[msckf]") {
  std::mt19937 rng(72);
  const FeatureJacobian J = randomFeature(rng, 4, 1.0, 8.0);
  const std::vector<int> columns = {6, 0, 6, 12};  // observations 0 and 2 on the same clone
  const int dim = 18;
  MatX H_f = J.H_f, H_o = scatter(J, columns, dim);
  VecX r_o = J.r;
  nullspaceProjectInPlace(H_f, H_o, r_o);
  MatX Lambda = MatX::Zero(dim, dim);
  VecX g = VecX::Zero(dim);
  addEliminatedFeature(J, columns, &Lambda, &g);
  const MatX Lambda_full = Lambda.selfadjointView<Eigen::Lower>();
  const MatX Lambda_ref = H_o.transpose() * H_o;
  CHECK((Lambda_full - Lambda_ref).cwiseAbs().maxCoeff() < 1e-12 * Lambda_ref.cwiseAbs().maxCoeff());
  CHECK((g - H_o.transpose() * r_o).cwiseAbs().maxCoeff() < 1e-12 * g.cwiseAbs().maxCoeff());
}

TEST_CASE("feature residual covariance and the projected gate statistic", "[msckf]") {
  std::mt19937 rng(73);
  for (const auto& [min_depth, max_depth] : {std::pair{1.0, 8.0}, std::pair{30.0, 50.0}}) {
    for (const int n : {2, 3, 11}) {
      const FeatureJacobian J = randomFeature(rng, n, min_depth, max_depth);
      const int dim = 6 * (n + 1);
      std::vector<int> columns;
      for (int k = n; k >= 1; --k) columns.push_back(6 * k);  // reversed, skipping slot 0
      const MatX P = randomSpd(rng, dim, 1e-4);
      const double var = 0.0025 * 0.0025;
      const MatX H = scatter(J, columns, dim);
      const MatX C_ref = H * P * H.transpose() + var * MatX::Identity(2 * n, 2 * n);
      const MatX C = featureResidualCovariance(J, P, columns, var);
      INFO("n = " << n << ", depth " << min_depth << ".." << max_depth);
      CHECK((C - C_ref).cwiseAbs().maxCoeff() < 1e-13 * C_ref.cwiseAbs().maxCoeff());
      CHECK(C == C.transpose());

      // Reference: S = N^T C N and r_o = N^T r with the explicit N^T (the projected identity).
      MatX H_f = J.H_f, Nt = MatX::Identity(2 * n, 2 * n);
      VecX r_o = J.r;
      nullspaceProjectInPlace(H_f, Nt, r_o);
      const MatX S = Nt * C_ref * Nt.transpose();
      const double d2_ref = r_o.dot(S.ldlt().solve(r_o));
      double d2 = -1.0;
      REQUIRE(projectedMahalanobisSquared(C, J.H_f, J.r, &d2));
      CHECK(d2 == Approx(d2_ref).epsilon(1e-9));
      CHECK(d2 > 0.0);
      // Larger residuals give a larger statistic: a scaled r scales it quadratically.
      double d2_scaled = 0.0;
      REQUIRE(projectedMahalanobisSquared(C, J.H_f, VecX(3.0 * J.r), &d2_scaled));
      CHECK(d2_scaled == Approx(9.0 * d2).epsilon(1e-12));
      // A residual inside range(H_f) is all feature error: nothing left to gate.
      double d2_feature = 1.0;
      REQUIRE(projectedMahalanobisSquared(C, J.H_f, VecX(J.H_f * Vec3(0.1, -0.2, 0.3)), &d2_feature));
      CHECK(d2_feature < 1e-20);  // d2 itself is of the order of the dof
    }
  }
}

TEST_CASE("feature elimination rejects bad input", "[msckf]") {
  std::mt19937 rng(74);
  const FeatureJacobian J = randomFeature(rng, 3, 1.0, 8.0);
  double d2 = 7.0;
  // A covariance that is not positive definite fails the gate and leaves d2 alone.
  CHECK_FALSE(projectedMahalanobisSquared(-MatX::Identity(6, 6), J.H_f, J.r, &d2));
  CHECK(d2 == 7.0);
  CHECK_THROWS_AS(projectedMahalanobisSquared(MatX::Identity(5, 5), J.H_f, J.r, &d2), std::invalid_argument);
  MatX Lambda = MatX::Zero(18, 18);
  VecX g = VecX::Zero(18);
  CHECK_THROWS_AS(addEliminatedFeature(J, std::vector<int>{0, 6}, &Lambda, &g), std::invalid_argument);       // 2 columns, 3 clones
  CHECK_THROWS_AS(addEliminatedFeature(J, std::vector<int>{0, 6, 13}, &Lambda, &g), std::invalid_argument);   // outside Lambda
  VecX g_short = VecX::Zero(17);
  CHECK_THROWS_AS(addEliminatedFeature(J, std::vector<int>{0, 6, 12}, &Lambda, &g_short), std::invalid_argument);
  CHECK_THROWS_AS(featureResidualCovariance(J, MatX::Identity(12, 12), std::vector<int>{0, 6, 12}, 1.0), std::invalid_argument);
}

TEST_CASE("projected rows are an orthonormal nullspace projection with the normal equations' Lambda and g", "[msckf]") {
  std::mt19937 rng(73);
  for (const auto& [min_depth, max_depth] : {std::pair{1.0, 8.0}, std::pair{30.0, 50.0}}) {
    for (const int n : {2, 3, 6, 11}) {
      const FeatureJacobian J = randomFeature(rng, n, min_depth, max_depth);
      const int dim = 6 * (n + 3);
      const std::vector<int> slots = shuffledSlots(rng, n + 3);
      const std::vector<int> columns(slots.begin(), slots.begin() + n);
      INFO("n = " << n << ", depth " << min_depth << ".." << max_depth);

      // Into a block of a larger matrix, as the updater stacks them; the rest stays.
      MatX stack = MatX::Constant(2 * n + 2, dim, 7.0);
      VecX r_stack = VecX::Constant(2 * n + 2, 7.0);
      projectedRowsInto(J, columns, stack.middleRows(1, 2 * n - 3), r_stack.segment(1, 2 * n - 3));
      const MatX H_o = stack.middleRows(1, 2 * n - 3);
      const VecX r_o = r_stack.segment(1, 2 * n - 3);
      CHECK((stack.row(0).array() == 7.0).all());
      CHECK((stack.bottomRows(4).array() == 7.0).all());
      CHECK(r_stack(0) == 7.0);

      // The same normal equations as the elimination (and so as the Givens projection).
      MatX Lambda = MatX::Zero(dim, dim);
      VecX g = VecX::Zero(dim);
      addEliminatedFeature(J, columns, &Lambda, &g);
      const MatX Lambda_full = Lambda.selfadjointView<Eigen::Lower>();
      const double scale = Lambda_full.cwiseAbs().maxCoeff();
      CHECK((H_o.transpose() * H_o - Lambda_full).cwiseAbs().maxCoeff() < 1e-12 * scale);
      CHECK((H_o.transpose() * r_o - g).cwiseAbs().maxCoeff() < 1e-12 * g.cwiseAbs().maxCoeff() + 1e-15);
      // |r_o| is the residual left after the best feature correction: |N^T r|.
      MatX H_f = J.H_f, H_x = scatter(J, columns, dim);
      VecX r_ref = J.r;
      nullspaceProjectInPlace(H_f, H_x, r_ref);
      CHECK(std::abs(r_o.norm() - r_ref.norm()) < 1e-12 * r_ref.norm() + 1e-15);
    }
  }
  const FeatureJacobian J = randomFeature(rng, 4, 1.0, 8.0);
  MatX wrong(4, 24);
  VecX r(5);
  CHECK_THROWS_AS(projectedRowsInto(J, std::vector<int>{0, 6, 12, 18}, wrong, r), std::invalid_argument);
}

TEST_CASE("feature elimination, covariance and gate with a ground row equal their dense forms", "[msckf][ground]") {
  std::mt19937 rng(75);
  std::normal_distribution<double> normal(0.0, 1.0);
  // The ground offset z_O_ground: not in the layout, in the first column
  // (before the clones), in the last one (after them, as the updater has it).
  enum class Offset { kNone, kFirst, kLast };
  for (const Offset offset : {Offset::kNone, Offset::kFirst, Offset::kLast})
  for (const int n : {2, 3, 7}) {
    FeatureJacobian J = randomFeature(rng, n, 1.0, 8.0);
    // A ground row on a middle observation, of the size of a bearing row.
    GroundRow row;
    row.observation = n / 2;
    for (int i = 0; i < 6; ++i) row.H_x(i) = normal(rng);
    for (int i = 0; i < 3; ++i) row.H_f(i) = normal(rng);
    row.r = 0.01 * normal(rng);
    row.H_offset = normal(rng);
    appendGroundRow(row, &J);
    const int dim = 6 * (n + 3) + (offset == Offset::kNone ? 0 : 1);
    std::vector<int> slots = shuffledSlots(rng, n + 3);
    if (offset == Offset::kFirst) {
      for (int& c : slots) ++c;
    }
    const int offset_column = offset == Offset::kNone ? -1 : offset == Offset::kFirst ? 0 : dim - 1;
    const FeatureColumns columns(std::vector<int>(slots.begin(), slots.begin() + n), offset_column);
    INFO("n = " << n << ", offset column " << offset_column);

    MatX H = scatter(J, columns.clone, dim);
    REQUIRE(H.rows() == 2 * n + 1);
    if (offset_column >= 0) H(2 * n, offset_column) = row.H_offset;
    MatX H_f = J.H_f, H_o = H;
    VecX r_o = J.r;
    nullspaceProjectInPlace(H_f, H_o, r_o);
    const MatX Lambda_ref = H_o.transpose() * H_o;
    const VecX g_ref = H_o.transpose() * r_o;

    MatX Lambda = MatX::Zero(dim, dim);
    VecX g = VecX::Zero(dim);
    addEliminatedFeature(J, columns, &Lambda, &g);
    const MatX Lambda_full = Lambda.selfadjointView<Eigen::Lower>();
    const double scale = Lambda_ref.cwiseAbs().maxCoeff();
    CHECK((Lambda_full - Lambda_ref).cwiseAbs().maxCoeff() < 1e-12 * scale);
    CHECK((g - g_ref).cwiseAbs().maxCoeff() < 1e-12 * g_ref.cwiseAbs().maxCoeff() + 1e-15);
    // The row adds information: without it the normal equations differ.
    FeatureJacobian plain = J;
    removeGroundRow(&plain);
    MatX Lambda_plain = MatX::Zero(dim, dim);
    VecX g_plain = VecX::Zero(dim);
    addEliminatedFeature(plain, columns, &Lambda_plain, &g_plain);
    CHECK((MatX(Lambda_plain.selfadjointView<Eigen::Lower>()) - Lambda_ref).cwiseAbs().maxCoeff() > 1e-3 * scale);

    // Projected rows: 2n + 1 - 3 of them, with the same normal equations.
    MatX rows(2 * n - 2, dim);
    VecX r_rows(2 * n - 2);
    projectedRowsInto(J, columns, rows, r_rows);
    CHECK((rows.transpose() * rows - Lambda_ref).cwiseAbs().maxCoeff() < 1e-12 * scale);
    CHECK((rows.transpose() * r_rows - g_ref).cwiseAbs().maxCoeff() < 1e-12 * g_ref.cwiseAbs().maxCoeff() + 1e-15);
    CHECK(r_rows.norm() == Approx(r_o.norm()).epsilon(1e-10));

    // Residual covariance and the gate statistic of 2n - 2 dof.
    const MatX P = randomSpd(rng, dim, 1e-4);
    const double var = 0.0025 * 0.0025;
    const MatX C_ref = H * P * H.transpose() + var * MatX::Identity(2 * n + 1, 2 * n + 1);
    const MatX C = featureResidualCovariance(J, P, columns, var);
    CHECK((C - C_ref).cwiseAbs().maxCoeff() < 1e-13 * C_ref.cwiseAbs().maxCoeff());
    CHECK(C == C.transpose());
    MatX H_f2 = J.H_f, Nt = MatX::Identity(2 * n + 1, 2 * n + 1);
    VecX r_o2 = J.r;
    nullspaceProjectInPlace(H_f2, Nt, r_o2);
    const double d2_ref = r_o2.dot((Nt * C_ref * Nt.transpose()).ldlt().solve(r_o2));
    double d2 = -1.0;
    REQUIRE(projectedMahalanobisSquared(C, J.H_f, J.r, &d2));
    CHECK(d2 == Approx(d2_ref).epsilon(1e-9));
  }
}
