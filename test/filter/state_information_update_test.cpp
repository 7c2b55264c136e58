#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "core/so3.h"
#include "filter/state.h"
#include "support/random_matrix.h"

using namespace skidvio;

namespace {

MatX randomMatrix(int rows, int cols, std::mt19937& rng) { return test::randomNormalMatrix(rows, cols, rng); }

/// A state with the manifold and `clones` clones, dense cross covariances
/// (random transitions between the clones and after the last one). With
/// `repeat_last`, the last clone is made twice without process noise in
/// between: P_cc (and P) are then singular (two identical clones).
State stateWithDenseCovariance(std::mt19937& rng, int clones, bool repeat_last) {
  StateInit init;
  init.t_ns = 1'000;
  init.imu.R_G_I = Exp(Vec3(0.4, -0.3, 1.2));
  init.imu.p_G_I = Vec3(1.0, -2.0, 0.5);
  init.imu.v_G_I = Vec3(0.8, 0.3, -0.1);
  init.P_imu = Mat15::Identity() * 1e-2;
  init.xi << 0.01, 0.27, -0.26, 0.9, 1.1;
  init.P_xi = Mat5::Identity() * 1e-3;
  init.use_manifold = true;
  init.P_m = Mat6::Identity() * 4e-2;
  State state(init);
  for (int k = 0; k <= clones; ++k) {
    if (k == clones && repeat_last) {
      state.applyImuPropagation(state.timeNs() + 1, state.imu(), Mat15::Identity(), Mat15::Zero(), Vec5::Zero());
      state.augmentClone();
    }
    const Mat15 Phi = Mat15::Identity() + 0.1 * Mat15(randomMatrix(15, 15, rng));
    const Mat15 B = randomMatrix(15, 15, rng);
    const Mat15 Qd = B * B.transpose() * 1e-3 + Mat15::Identity() * 1e-4;
    ImuState next = state.imu();
    next.p_G_I += 0.1 * next.v_G_I;
    next.R_G_I = next.R_G_I * Exp(Vec3(0.01, 0.02, -0.03));
    state.applyImuPropagation(state.timeNs() + 100'000'000, next, Phi, Qd, Vec5::Constant(1e-5));
    if (k < clones) state.augmentClone();  // the last step moves the IMU away from the last clone
  }
  return state;
}

int totalSize(const std::vector<StateBlock>& blocks) {
  int d = 0;
  for (const StateBlock& b : blocks) d += b.size;
  return d;
}

// Updates copies of `prior` with (H, r, R) in standard form and from the normal
// equations, and checks they agree: covariance, every variable, health.
void requireSameUpdate(const State& prior, const MatX& H, const std::vector<StateBlock>& blocks, const VecX& r,
                       const MatX& R, HealthCheckLevel health = HealthCheckLevel::kFull) {
  State standard = prior;
  REQUIRE(standard.update(H, blocks, r, R).ok());
  const MatX Rinv_H = R.ldlt().solve(H);
  const MatX Lambda = H.transpose() * Rinv_H;
  const VecX g = Rinv_H.transpose() * r;
  State information = prior;
  const UpdateResult res = information.updateInformation(Lambda, g, blocks);
  REQUIRE(res.ok());
  CHECK(res.dof == 0);
  const double scale = prior.covariance().cwiseAbs().maxCoeff();
  const VecX moved = boxminus(standard, prior);
  CHECK(moved.norm() > 1e-6);  // the update did something
  CHECK((information.covariance() - standard.covariance()).cwiseAbs().maxCoeff() < 1e-9 * scale);
  CHECK(boxminus(information, standard).cwiseAbs().maxCoeff() < 1e-9 * moved.cwiseAbs().maxCoeff());
  // And reduced the uncertainty by much more than that tolerance.
  CHECK((prior.covariance() - standard.covariance()).cwiseAbs().maxCoeff() > 1e-3 * scale);
  CHECK(information.covariance() == information.covariance().transpose());
  INFO(information.checkHealth(health).describe());
  CHECK(information.checkHealth(health).ok());
  CHECK(boxminus(information.imuFej(), prior.imuFej()).norm() == 0.0);
}

}  // namespace

TEST_CASE("update from the normal equations equals the standard update", "[state]") {
  std::mt19937 rng(81);
  const State prior = stateWithDenseCovariance(rng, 5, false);
  std::vector<TimeNs> t;
  for (const auto& kv : prior.clones()) t.push_back(kv.first);
  // Compact blocks out of order and with gaps: two clones, xi, the manifold, the velocity.
  const std::vector<StateBlock> blocks = {prior.cloneBlock(t[3]), State::xiBlock(), prior.cloneBlock(t[0]),
                                          prior.manifoldBlock(), {ImuErr::kVel, 3}};
  const int d = totalSize(blocks);
  for (const int m : {60, d, 4}) {  // tall (the MSCKF case), square, and a rank-4 Lambda
    INFO("rows " << m);
    const MatX H = randomMatrix(m, d, rng);
    const MatX B = randomMatrix(m, m, rng);
    const MatX R = B * B.transpose() * 1e-3 + MatX::Identity(m, m) * 1e-2;  // correlated noise
    const VecX r = 0.1 * randomMatrix(m, 1, rng);
    requireSameUpdate(prior, H, blocks, r, R);
  }
  // A block given twice adds up, as in update().
  const std::vector<StateBlock> twice = {prior.cloneBlock(t[1]), prior.cloneBlock(t[4]), prior.cloneBlock(t[1])};
  requireSameUpdate(prior, randomMatrix(30, 18, rng), twice, 0.1 * randomMatrix(30, 1, rng),
                    MatX::Identity(30, 30) * 1e-2);
}

TEST_CASE("update from the normal equations works with a singular clone covariance", "[state]") {
  std::mt19937 rng(82);
  // The last two clones are the same pose: P_cc has a 6-dimensional nullspace.
  const State prior = stateWithDenseCovariance(rng, 3, true);
  std::vector<StateBlock> blocks;
  for (const auto& kv : prior.clones()) blocks.push_back(kv.second.block());
  const int d = totalSize(blocks);
  const MatX P_cc = prior.covarianceOf(blocks);
  REQUIRE(P_cc.ldlt().vectorD().minCoeff() < 1e-12 * P_cc.diagonal().maxCoeff());  // really singular
  const MatX H = randomMatrix(50, d, rng);
  // P itself is singular too (positive semidefinite): only its diagonal is checked.
  requireSameUpdate(prior, H, blocks, 0.1 * randomMatrix(50, 1, rng), MatX::Identity(50, 50) * 1e-2,
                    HealthCheckLevel::kDiagonal);
}

TEST_CASE("a failed update from the normal equations reports and changes nothing", "[state]") {
  std::mt19937 rng(83);
  State state = stateWithDenseCovariance(rng, 2, false);
  const State before = state;
  const std::vector<StateBlock> blocks = {{ImuErr::kPos, 3}};
  MatX Lambda = MatX::Identity(3, 3);
  Lambda(1, 2) = Lambda(2, 1) = std::nan("");
  CHECK(state.updateInformation(Lambda, VecX::Ones(3), blocks).status == UpdateStatus::kNonFiniteInput);
  CHECK(state.covariance() == before.covariance());
  CHECK(boxminus(state, before).norm() == 0.0);
  // An indefinite Lambda (no measurement has one) is refused the same way.
  MatX indefinite = MatX::Identity(3, 3);
  indefinite(1, 1) = -4.0;
  CHECK(state.updateInformation(indefinite, VecX::Ones(3), blocks).status ==
        UpdateStatus::kInnovationNotPositiveDefinite);
  CHECK(state.covariance() == before.covariance());
  CHECK(boxminus(state, before).norm() == 0.0);
  // A zero Lambda carries no information: applied, nothing changes.
  CHECK(state.updateInformation(MatX::Zero(3, 3), VecX::Zero(3), blocks).ok());
  CHECK(state.covariance() == before.covariance());
  // Nothing to update with is a no-op.
  CHECK(state.updateInformation(MatX(0, 0), VecX(0), {}).ok());
  CHECK(state.covariance() == before.covariance());
  // Sizes that do not fit are programmer errors.
  CHECK_THROWS_AS(state.updateInformation(MatX::Identity(3, 3), VecX::Ones(2), blocks), std::invalid_argument);
  CHECK_THROWS_AS(state.updateInformation(MatX::Identity(4, 4), VecX::Ones(4), blocks), std::invalid_argument);
  CHECK_THROWS_AS(state.updateInformation(MatX::Identity(3, 3), VecX::Ones(3), {{state.dim() - 2, 3}}),
                  std::invalid_argument);
}

TEST_CASE("updates from the normal equations keep a badly scaled covariance positive semidefinite", "[state]") {
  // A sliding window as the MSCKF keeps it: clones added and marginalized,
  // precise feature information (pixel-level noise) on the relative poses
  // only, so the absolute position walks to metres while the relative poses
  // stay at millimetres: P's eigenvalues span 1e10. The earlier form of
  // updateInformation (an LU of I + Lambda P_cc, not symmetric in rounding)
  // drifted to negative eigenvalues here.
  std::mt19937 rng(84);
  StateInit init;
  init.t_ns = 1'000;
  init.P_imu = Mat15::Identity() * 1e-4;
  init.P_xi = Mat5::Identity() * 1e-4;
  State state(init);
  constexpr int kWindow = 11;
  double worst = 0.0;
  for (int step = 0; step < 150; ++step) {
    Mat15 Phi = Mat15::Identity();
    Phi.block<3, 3>(ImuErr::kPos, ImuErr::kVel) = Mat3::Identity() * 0.1;
    Phi.block<3, 3>(ImuErr::kVel, ImuErr::kTheta) = 0.1 * Mat3(randomMatrix(3, 3, rng));
    Mat15 Qd = Mat15::Identity() * 1e-8;
    Qd.block<3, 3>(ImuErr::kPos, ImuErr::kPos) = Mat3::Identity() * 2e-2;  // the walk nothing observes
    Qd.block<3, 3>(ImuErr::kVel, ImuErr::kVel) = Mat3::Identity() * 1e-5;
    state.applyImuPropagation(state.timeNs() + 100'000'000, state.imu(), Phi, Qd, Vec5::Constant(1e-8));
    state.augmentClone();
    if (static_cast<int>(state.clones().size()) > kWindow) state.marginalizeClone(state.clones().begin()->first);
    std::vector<StateBlock> blocks;
    for (const auto& kv : state.clones()) blocks.push_back(kv.second.block());
    const int d = totalSize(blocks);
    if (d < 12) continue;
    // Rows on the differences of consecutive clones: blind to a common shift.
    const int m = 3 * d;
    MatX H = MatX::Zero(m, d);
    for (int i = 0; i < m; ++i) {
      const int c = 6 * (i % (d / 6 - 1));
      const MatX row = randomMatrix(1, 6, rng);
      H.block(i, c, 1, 6) = row;
      H.block(i, c + 6, 1, 6) = -row;
    }
    const double sigma = 1e-3;
    const MatX Lambda = H.transpose() * H / (sigma * sigma);
    const VecX g = H.transpose() * (sigma * randomMatrix(m, 1, rng)) / (sigma * sigma);
    REQUIRE(state.updateInformation(Lambda, g, blocks).ok());
    const MatX P = state.covariance();
    const Eigen::SelfAdjointEigenSolver<MatX> eig(P, Eigen::EigenvaluesOnly);
    worst = std::min(worst, eig.eigenvalues()(0) / eig.eigenvalues()(P.rows() - 1));
  }
  INFO("most negative eigenvalue of P relative to its largest: " << worst);
  CHECK(worst > -1e-14);
}
