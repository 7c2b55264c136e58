#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "core/so3.h"
#include "filter/state.h"

using namespace skidvio;

namespace {

ImuState someImu() {
  ImuState x;
  x.R_G_I = Exp(Vec3(0.4, -0.3, 1.2));
  x.p_G_I = Vec3(1.0, -2.0, 0.5);
  x.v_G_I = Vec3(0.8, 0.3, -0.1);
  x.b_g = Vec3(0.02, -0.01, 0.03);
  x.b_a = Vec3(0.1, -0.2, 0.15);
  return x;
}

StateInit someInit(bool use_manifold) {
  StateInit init;
  init.t_ns = 1'000;
  init.imu = someImu();
  init.P_imu = Mat15::Identity() * 1e-2;
  init.xi = (Vec5() << 0.01, 0.27, -0.26, 0.9, 1.1).finished();
  init.P_xi = Mat5::Identity() * 1e-3;
  init.use_manifold = use_manifold;
  init.m = (Vec6() << 0.01, -0.02, 0.005, 0.1, -0.05, 0.3).finished();
  init.P_m = Mat6::Identity() * 4e-2;
  return init;
}

/// Moves the state in time with a random (well-conditioned) transition, so
/// the covariance gets dense cross terms between the IMU and everything else.
void stir(State& state, TimeNs dt_ns, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  Mat15 Phi = Mat15::Identity();
  for (int i = 0; i < 15; ++i)
    for (int j = 0; j < 15; ++j) Phi(i, j) += u(rng);
  Mat15 A;
  for (int i = 0; i < 15; ++i)
    for (int j = 0; j < 15; ++j) A(i, j) = u(rng);
  const Mat15 Qd = A * A.transpose() * 1e-2 + Mat15::Identity() * 1e-4;
  ImuState next = state.imu();
  next.p_G_I += next.v_G_I * toSeconds(dt_ns);
  next.R_G_I = next.R_G_I * Exp(Vec3(0.01, 0.02, -0.03));
  state.applyImuPropagation(state.timeNs() + dt_ns, next, Phi, Qd, Vec5::Constant(1e-5));
}

/// A state with three clones and a dense, positive definite covariance.
State denseState(bool use_manifold, std::mt19937& rng) {
  State state(someInit(use_manifold));
  for (int k = 0; k < 3; ++k) {
    stir(state, 100'000'000, rng);
    state.augmentClone();
  }
  stir(state, 100'000'000, rng);
  return state;
}

VecX randomVector(int n, double scale, std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, scale);
  VecX v(n);
  for (int i = 0; i < n; ++i) v(i) = g(rng);
  return v;
}

}  // namespace

TEST_CASE("IMU state boxplus and boxminus are inverse", "[state]") {
  const ImuState x = someImu();
  Vec15 d;
  d << 0.3, -0.2, 0.1, 1.0, 2.0, -3.0, 0.5, -0.5, 0.25, 0.01, 0.02, -0.03, 0.1, 0.2, -0.3;
  CHECK((boxminus(boxplus(x, d), x) - d).norm() < 1e-12);
  // Rotation near pi.
  d.head<3>() = Vec3(1.0, 2.0, -1.0).normalized() * (M_PI - 1e-4);
  CHECK((boxminus(boxplus(x, d), x) - d).norm() < 1e-9);
  // Right perturbation: R [+] d = R Exp(d_theta).
  CHECK((boxplus(x, d).R_G_I - x.R_G_I * Exp(d.head<3>())).norm() < 1e-15);
  CHECK(boxminus(x, x).norm() == 0.0);
}

TEST_CASE("state layout: fixed blocks, optional manifold, clones after them", "[state]") {
  const State with_m(someInit(true));
  CHECK(with_m.dim() == 26);
  CHECK(State::imuBlock().offset == 0);
  CHECK(State::imuBlock().size == 15);
  CHECK(State::imuPoseBlock().size == 6);
  CHECK(State::xiBlock().offset == 15);
  CHECK(State::xiBlock().size == 5);
  CHECK(with_m.manifoldBlock().offset == 20);
  CHECK(with_m.manifoldBlock().size == 6);
  CHECK(with_m.timeNs() == 1'000);
  CHECK(with_m.checkHealth(HealthCheckLevel::kFull).ok());

  State without_m(someInit(false));
  CHECK(without_m.dim() == 20);
  CHECK_FALSE(without_m.hasManifold());
  CHECK_THROWS_AS(without_m.manifoldBlock(), std::invalid_argument);
  CHECK_THROWS_AS(without_m.manifold(), std::invalid_argument);
  const TimeNs key = without_m.augmentClone();
  CHECK(key == 1'000);
  CHECK(without_m.cloneBlock(key).offset == 20);
  CHECK(without_m.dim() == 26);
  CHECK_THROWS_AS(without_m.augmentClone(), std::invalid_argument);  // same timestamp twice
  CHECK_THROWS_AS(without_m.cloneBlock(999), std::invalid_argument);
  CHECK_THROWS_AS(without_m.marginalizeClone(999), std::invalid_argument);

  StateInit bad = someInit(true);
  bad.P_xi(2, 2) = -1.0;
  CHECK_THROWS_AS(State(bad), std::invalid_argument);
  bad = someInit(true);
  bad.P_imu(0, 1) = 1e-3;  // not symmetric
  CHECK_THROWS_AS(State(bad), std::invalid_argument);
  bad = someInit(true);
  bad.P_m(0, 0) = std::nan("");
  CHECK_THROWS_AS(State(bad), std::invalid_argument);
}

TEST_CASE("state layout: the ground offset after t_d (or m, or xi), before the clones", "[state]") {
  for (const bool m : {false, true}) {
    for (const bool t_d : {false, true}) {
      StateInit init = someInit(m);
      init.use_camera_time_offset = t_d;
      init.P_camera_time_offset = 4e-6;
      init.use_ground_offset = true;
      init.ground_offset_m = -0.015;
      init.P_ground_offset = 9e-4;
      State state(init);
      INFO("manifold " << m << ", t_d " << t_d);
      const int expected = 20 + (m ? 6 : 0) + (t_d ? 1 : 0);
      REQUIRE(state.hasGroundOffset());
      CHECK(state.groundOffsetBlock().offset == expected);
      CHECK(state.groundOffsetBlock().size == 1);
      CHECK(state.dim() == expected + 1);
      CHECK(state.groundOffset() == -0.015);
      CHECK(state.covariance()(expected, expected) == 9e-4);
      if (t_d) CHECK(state.covariance()(state.cameraTimeOffsetBlock().offset, state.cameraTimeOffsetBlock().offset) == 4e-6);
      const TimeNs key = state.augmentClone();
      CHECK(state.cloneBlock(key).offset == expected + 1);
      // boxplus moves it by its own entry; boxminus gives it back.
      VecX d = VecX::Zero(state.dim());
      d(expected) = 0.01;
      const State moved = boxplus(state, d);
      CHECK(moved.groundOffset() == Approx(-0.005).epsilon(1e-12));
      CHECK((boxminus(moved, state) - d).norm() < 1e-15);
    }
  }
  const State without(someInit(true));
  CHECK_FALSE(without.hasGroundOffset());
  CHECK(without.groundOffset() == 0.0);
  CHECK_THROWS_AS(without.groundOffsetBlock(), std::invalid_argument);
  StateInit with = someInit(true);
  with.use_ground_offset = true;
  CHECK_THROWS_AS(boxminus(State(with), without), std::invalid_argument);
  with.P_ground_offset = 0.0;
  CHECK_THROWS_AS(State(with), std::invalid_argument);
  with.P_ground_offset = 1e-4;
  with.ground_offset_m = std::nan("");
  CHECK_THROWS_AS(State(with), std::invalid_argument);
}

TEST_CASE("clone augmentation copies the IMU pose rows and columns", "[state]") {
  std::mt19937 rng(7);
  State state = denseState(true, rng);
  const MatX P = state.covariance();
  const int n = state.dim();
  const TimeNs t = state.timeNs();
  state.augmentClone();
  const Clone& c = state.clone(t);
  CHECK(c.offset == n);
  CHECK(state.dim() == n + 6);
  CHECK(state.clones().size() == 4);
  // The clone is the IMU pose, its first estimate too.
  CHECK(boxminus(c.T_G_I, state.imu().pose()).norm() == 0.0);
  CHECK(boxminus(c.T_G_I_fej, state.imu().pose()).norm() == 0.0);
  const MatX& P_new = state.covariance();
  CHECK(P_new.topLeftCorner(n, n) == P);
  CHECK(P_new.block(n, n, 6, 6) == P.topLeftCorner(6, 6));  // clone block = IMU pose block
  CHECK(P_new.block(n, 0, 6, n) == P.topRows(6));           // cross terms with everything
  CHECK(P_new.block(0, n, n, 6) == P.leftCols(6));
  CHECK(P_new == P_new.transpose());
  // The copy is exactly correlated with the IMU pose: P is singular along
  // [I_pose, -I_clone], as it must be.
  VecX v = VecX::Zero(n + 6);
  v.head(6) = randomVector(6, 1.0, rng);
  v.tail(6) = -v.head(6);
  CHECK(v.dot(P_new * v) < 1e-14);
}

TEST_CASE("marginalizing a clone removes its rows and shifts the later ones", "[state]") {
  std::mt19937 rng(11);
  State state = denseState(false, rng);
  std::vector<TimeNs> keys;
  for (const auto& kv : state.clones()) keys.push_back(kv.first);
  REQUIRE(keys.size() == 3);
  const State before = state;

  state.marginalizeClone(keys[1]);  // the middle one
  CHECK(state.dim() == before.dim() - 6);
  CHECK_FALSE(state.hasClone(keys[1]));
  CHECK(state.clone(keys[0]).offset == before.clone(keys[0]).offset);
  CHECK(state.clone(keys[2]).offset == before.clone(keys[2]).offset - 6);
  // Every remaining block (and cross block) is what it was.
  std::vector<StateBlock> kept_now = {State::imuBlock(), State::xiBlock(), state.cloneBlock(keys[0]),
                                      state.cloneBlock(keys[2])};
  std::vector<StateBlock> kept_before = {State::imuBlock(), State::xiBlock(), before.cloneBlock(keys[0]),
                                         before.cloneBlock(keys[2])};
  CHECK(state.covarianceOf(kept_now) == before.covarianceOf(kept_before));
  CHECK(state.covarianceOf(kept_now) == state.covariance());  // nothing else is left
  CHECK(boxminus(state.clone(keys[2]).T_G_I, before.clone(keys[2]).T_G_I).norm() == 0.0);

  // Oldest, then the last one: back to no clones.
  state.marginalizeClone(keys[0]);
  CHECK(state.clone(keys[2]).offset == 20);
  state.marginalizeClone(keys[2]);
  CHECK(state.dim() == 20);
  CHECK(state.clones().empty());
  CHECK(state.covariance() == before.covarianceOf({State::imuBlock(), State::xiBlock()}));
  CHECK(state.checkHealth(HealthCheckLevel::kFull).ok());
}

TEST_CASE("whole-state boxplus and boxminus are inverse", "[state]") {
  std::mt19937 rng(3);
  const State x = denseState(true, rng);
  VecX d = randomVector(x.dim(), 0.3, rng);
  const State y = boxplus(x, d);
  CHECK((boxminus(y, x) - d).norm() < 1e-12);
  CHECK(boxminus(x, x).norm() == 0.0);
  // Each variable moved by its own part, the first estimates did not.
  for (const auto& kv : x.clones()) {
    const Clone& cy = y.clone(kv.first);
    CHECK((boxminus(cy.T_G_I, kv.second.T_G_I) - d.segment<6>(kv.second.offset)).norm() < 1e-12);
    CHECK(boxminus(cy.T_G_I_fej, kv.second.T_G_I_fej).norm() == 0.0);
  }
  CHECK((y.xi() - x.xi() - d.segment<5>(15)).norm() < 1e-15);
  CHECK((y.manifold() - x.manifold() - d.segment<6>(20)).norm() < 1e-15);
  CHECK(boxminus(y.imuFej(), x.imuFej()).norm() == 0.0);
  CHECK_THROWS_AS(boxplus(x, VecX::Zero(x.dim() - 1)), std::invalid_argument);
  State z = x;
  z.marginalizeClone(z.clones().begin()->first);
  CHECK_THROWS_AS(boxminus(z, x), std::invalid_argument);
}

TEST_CASE("EKF update equals the closed-form linear-Gaussian posterior", "[state]") {
  // With r = H dx + n, dx ~ N(0, P), n ~ N(0, R), the posterior of dx is
  //   P+ = (P^-1 + H^T R^-1 H)^-1,  dx+ = P+ H^T R^-1 r   (information form).
  std::mt19937 rng(5);
  const State prior = denseState(true, rng);
  const int n = prior.dim();
  const auto clones = prior.clones();
  const TimeNs t_a = clones.begin()->first, t_b = clones.rbegin()->first;
  // A compact H over: the velocity, a clone, xi and another clone.
  const std::vector<StateBlock> blocks = {{ImuErr::kVel, 3}, prior.cloneBlock(t_b), State::xiBlock(),
                                          prior.cloneBlock(t_a)};
  const int m = 7;
  MatX H(m, 3 + 6 + 5 + 6);
  for (int i = 0; i < H.rows(); ++i)
    for (int j = 0; j < H.cols(); ++j) H(i, j) = randomVector(1, 1.0, rng)(0);
  MatX A = MatX::Random(m, m);
  const MatX R = A * A.transpose() * 0.01 + MatX::Identity(m, m) * 0.01;
  const VecX r = randomVector(m, 0.1, rng);

  // The same H, dense over the full state.
  MatX H_full = MatX::Zero(m, n);
  int col = 0;
  for (const StateBlock& b : blocks) {
    H_full.middleCols(b.offset, b.size) += H.middleCols(col, b.size);
    col += b.size;
  }
  const MatX& P = prior.covariance();
  const MatX P_post = (P.inverse() + H_full.transpose() * R.inverse() * H_full).inverse();
  const VecX dx_post = P_post * H_full.transpose() * R.inverse() * r;
  const MatX S = H_full * P * H_full.transpose() + R;
  const double chi2 = r.dot(S.ldlt().solve(r));

  State compact = prior;
  const UpdateResult res = compact.update(H, blocks, r, R);
  REQUIRE(res.ok());
  CHECK(res.dof == m);
  CHECK(res.mahalanobis_sq == Approx(chi2).epsilon(1e-9));
  const double scale = P.cwiseAbs().maxCoeff();
  CHECK((compact.covariance() - P_post).cwiseAbs().maxCoeff() < 1e-9 * scale);
  CHECK((boxminus(compact, prior) - dx_post).cwiseAbs().maxCoeff() < 1e-9);
  CHECK(compact.covariance() == compact.covariance().transpose());
  CHECK(compact.checkHealth(HealthCheckLevel::kFull).ok());
  // Updates do not touch first estimates.
  CHECK(boxminus(compact.imuFej(), prior.imuFej()).norm() == 0.0);
  CHECK(boxminus(compact.clone(t_a).T_G_I_fej, prior.clone(t_a).T_G_I_fej).norm() == 0.0);
  CHECK(boxminus(compact.clone(t_a).T_G_I, prior.clone(t_a).T_G_I).norm() > 0.0);

  State dense = prior;
  REQUIRE(dense.update(H_full, r, R).ok());
  CHECK((dense.covariance() - compact.covariance()).cwiseAbs().maxCoeff() < 1e-12 * scale);
  CHECK((boxminus(dense, compact)).cwiseAbs().maxCoeff() < 1e-12);

  // H P H^T, for gating, agrees with S - R.
  CHECK((prior.projectCovariance(H, blocks) - (S - R)).cwiseAbs().maxCoeff() < 1e-12 * S.cwiseAbs().maxCoeff());
}

TEST_CASE("a failed update reports and changes nothing", "[state]") {
  std::mt19937 rng(9);
  State state = denseState(false, rng);
  const State before = state;
  const MatX H = MatX::Identity(3, 3);
  const std::vector<StateBlock> blocks = {{ImuErr::kPos, 3}};
  // S = H P H^T + R not positive definite.
  const UpdateResult bad_R = state.update(H, blocks, VecX::Ones(3), -10.0 * MatX::Identity(3, 3));
  CHECK(bad_R.status == UpdateStatus::kInnovationNotPositiveDefinite);
  VecX r_nan = VecX::Ones(3);
  r_nan(1) = std::nan("");
  CHECK(state.update(H, blocks, r_nan, MatX::Identity(3, 3)).status == UpdateStatus::kNonFiniteInput);
  CHECK(state.covariance() == before.covariance());
  CHECK(boxminus(state, before).norm() == 0.0);
  // An empty update is a no-op.
  CHECK(state.update(MatX(0, 3), blocks, VecX(0), MatX(0, 0)).ok());
  // Sizes that do not fit are programmer errors.
  CHECK_THROWS_AS(state.update(MatX::Identity(3, 4), blocks, VecX::Ones(3), MatX::Identity(3, 3)),
                  std::invalid_argument);
  CHECK_THROWS_AS(state.update(H, {{state.dim() - 2, 3}}, VecX::Ones(3), MatX::Identity(3, 3)),
                  std::invalid_argument);
  CHECK_THROWS_AS(state.update(H, blocks, VecX::Ones(2), MatX::Identity(3, 3)), std::invalid_argument);
}

TEST_CASE("an update that would leave a bad diagonal is undone", "[state]") {
  // P slightly indefinite in the first two rotation errors (correlation
  // 1 + 1e-4, the kind of rounding a singular P accumulates), and a
  // measurement of the first one so precise that the second one's variance
  // would become 0.01 - 0.010001^2 / 0.01 < 0.
  State state(someInit(false));
  Mat15 Qd = Mat15::Zero();
  Qd(0, 1) = Qd(1, 0) = 0.010001;
  state.applyImuPropagation(state.timeNs(), state.imu(), Mat15::Identity(), Qd, Vec5::Zero());
  REQUIRE(state.checkHealth(HealthCheckLevel::kDiagonal).ok());
  const State before = state;
  const MatX H = MatX::Identity(1, 1);
  const std::vector<StateBlock> blocks = {{ImuErr::kTheta, 1}};
  const VecX r = VecX::Constant(1, 0.05);
  const double R = 1e-12;

  SECTION("standard form") {
    const UpdateResult result = state.update(H, blocks, r, MatX::Constant(1, 1, R));
    CHECK(result.status == UpdateStatus::kCovarianceUnhealthy);
    CHECK(result.health.problem == CovarianceProblem::kNonPositiveDiagonal);
    CHECK(result.health.row == ImuErr::kTheta + 1);
  }
  SECTION("normal equations") {
    const UpdateResult result = state.updateInformation(H / R, r / R, blocks);
    CHECK(result.status == UpdateStatus::kCovarianceUnhealthy);
    CHECK(result.health.row == ImuErr::kTheta + 1);
  }
  CHECK(boxminus(state, before).norm() == 0.0);
  CHECK((state.covariance() - before.covariance()).cwiseAbs().maxCoeff() < 1e-15);
  CHECK(state.covariance() == state.covariance().transpose());
  CHECK(state.checkHealth(HealthCheckLevel::kDiagonal).ok());
  // A measurement the indefinite direction does not break still goes in.
  CHECK(state.update(H, blocks, r, MatX::Constant(1, 1, 1e-2)).ok());
  CHECK(boxminus(state, before).norm() > 0.0);
}

TEST_CASE("the health check finds what is wrong and says where", "[state]") {
  State state(someInit(false));
  CHECK(state.checkHealth(HealthCheckLevel::kFull).ok());
  CHECK(state.checkHealth().describe() == "covariance healthy");
  const ImuState x = state.imu();

  SECTION("negative diagonal") {
    Mat15 Qd = Mat15::Zero();
    Qd(ImuErr::kVel + 1, ImuErr::kVel + 1) = -1.0;
    state.applyImuPropagation(state.timeNs(), x, Mat15::Identity(), Qd, Vec5::Zero());
    const CovarianceHealth h = state.checkHealth();
    CHECK(h.problem == CovarianceProblem::kNonPositiveDiagonal);
    CHECK(h.row == ImuErr::kVel + 1);
    CHECK(h.describe().find("non-positive diagonal at (7, 7)") != std::string::npos);
  }
  SECTION("not finite") {
    Mat15 Phi = Mat15::Identity();
    Phi(ImuErr::kBa, ImuErr::kBa) = std::numeric_limits<double>::infinity();
    state.applyImuPropagation(state.timeNs(), x, Phi, Mat15::Zero(), Vec5::Zero());
    CHECK(state.checkHealth().problem == CovarianceProblem::kNonFinite);
  }
  SECTION("correlation above one: only the full check sees it") {
    Mat15 Qd = Mat15::Zero();
    Qd(0, 1) = Qd(1, 0) = 0.1;  // |P01| = 0.1 > sqrt(0.01 * 0.01)
    state.applyImuPropagation(state.timeNs(), x, Mat15::Identity(), Qd, Vec5::Zero());
    CHECK(state.checkHealth(HealthCheckLevel::kDiagonal).ok());
    CHECK(state.checkHealth(HealthCheckLevel::kFull).problem == CovarianceProblem::kCorrelationAboveOne);
  }
  SECTION("indefinite with every correlation below one") {
    // [[1, .9, .9], [.9, 1, -.9], [.9, -.9, 1]] * 0.01 has a negative eigenvalue.
    Mat15 Qd = Mat15::Zero();
    Qd(0, 1) = Qd(1, 0) = 0.009;
    Qd(0, 2) = Qd(2, 0) = 0.009;
    Qd(1, 2) = Qd(2, 1) = -0.009;
    state.applyImuPropagation(state.timeNs(), x, Mat15::Identity(), Qd, Vec5::Zero());
    CHECK(state.checkHealth(HealthCheckLevel::kDiagonal).ok());
    CHECK(state.checkHealth(HealthCheckLevel::kFull).problem == CovarianceProblem::kNotPositiveDefinite);
  }
}

TEST_CASE("reparameterizing the manifold transforms its rows and columns", "[state]") {
  std::mt19937 rng(13);
  State state = denseState(true, rng);
  const State before = state;
  Mat6 A = Mat6::Identity();
  A(3, 0) = 0.5;  // e.g. b1' = b1 + a1 dx after moving the anchor
  A(5, 3) = -0.2;
  const Vec6 m_new = A * before.manifold();
  state.reparameterizeManifold(A, m_new);
  const StateBlock mb = state.manifoldBlock();
  const MatX& P0 = before.covariance();
  const MatX& P1 = state.covariance();
  CHECK((P1.block(mb.offset, mb.offset, 6, 6) - A * P0.block(mb.offset, mb.offset, 6, 6) * A.transpose())
            .cwiseAbs()
            .maxCoeff() < 1e-15);
  CHECK((P1.block(mb.offset, 0, 6, 15) - A * P0.block(mb.offset, 0, 6, 15)).cwiseAbs().maxCoeff() < 1e-15);
  CHECK(P1.block(0, 0, 15, 15) == P0.block(0, 0, 15, 15));
  CHECK(P1 == P1.transpose());
  CHECK(state.manifold() == m_new);
  CHECK(state.manifoldFej() == m_new);
}
