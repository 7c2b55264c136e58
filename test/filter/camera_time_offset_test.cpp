// The camera-IMU time offset t_d in the state (filter/camera_time_offset.h,
// docs/camera_time_offset.md): its place in the state, the capture-time
// Jacobian J = [w_I; v_G_I] against numerical differentiation of the
// propagated pose, the clone augmentation with J, and the key-time column of
// the updates that see a clone as the pose at its key.
#include <catch2/catch.hpp>

#include <random>

#include "core/so3.h"
#include "filter/camera_time_offset.h"
#include "filter/imu_propagator.h"
#include "filter/msckf_feature_jacobian.h"
#include "filter/state.h"
#include "support/numerical_jacobian.h"
#include "support/random_matrix.h"

using namespace skidvio;

namespace {

ImuState movingImu() {
  ImuState x;
  x.R_G_I = Exp(Vec3(0.1, -0.2, 0.7));
  x.p_G_I = Vec3(3.0, -1.0, 0.2);
  x.v_G_I = Vec3(1.1, -0.4, 0.05);
  x.b_g = Vec3(0.003, -0.002, 0.001);
  x.b_a = Vec3(0.02, 0.01, -0.03);
  return x;
}

StateInit initWithTimeOffset(bool use_manifold) {
  StateInit init;
  init.t_ns = 1'000;
  init.imu = movingImu();
  init.P_imu = Mat15::Identity() * 1e-2;
  init.P_xi = Mat5::Identity() * 1e-3;
  init.xi = (Vec5() << 0.01, 0.27, -0.26, 0.9, 1.1).finished();
  init.use_manifold = use_manifold;
  init.use_camera_time_offset = true;
  init.camera_time_offset_s = 0.012;
  init.P_camera_time_offset = 4e-4;
  return init;
}

// Dense cross terms between the IMU pose and t_d, as after a few updates.
void correlate(State& state, std::mt19937& rng) {
  const MatX H = test::randomNormalMatrix(4, state.dim(), rng);
  REQUIRE(state.update(H, VecX::Zero(4), MatX::Identity(4, 4) * 0.1).ok());
}

}  // namespace

TEST_CASE("t_d is a block of its own after m, before the clones", "[camera_time_offset][state]") {
  for (const bool manifold : {false, true}) {
    State state(initWithTimeOffset(manifold));
    const StateBlock b = state.cameraTimeOffsetBlock();
    CHECK(b.size == 1);
    CHECK(b.offset == (manifold ? 26 : 20));
    CHECK(state.dim() == b.offset + 1);
    CHECK(state.cameraTimeOffset() == 0.012);
    CHECK(state.covariance()(b.offset, b.offset) == 4e-4);
    state.augmentClone();
    CHECK(state.clones().begin()->second.offset == b.offset + 1);
    // boxplus moves t_d additively, boxminus gives it back.
    VecX dx = VecX::Zero(state.dim());
    dx(b.offset) = -0.005;
    const State moved = boxplus(state, dx);
    CHECK(moved.cameraTimeOffset() == Approx(0.007));
    CHECK(boxminus(moved, state)(b.offset) == Approx(-0.005));
  }
  StateInit without = initWithTimeOffset(false);
  without.use_camera_time_offset = false;
  State plain(without);
  CHECK(plain.dim() == 20);
  CHECK(plain.cameraTimeOffset() == 0.0);
  CHECK_THROWS_AS(plain.cameraTimeOffsetBlock(), std::invalid_argument);
  CHECK_THROWS_AS(plain.augmentClone(Vec6::Constant(1.0)), std::invalid_argument);
  without.use_camera_time_offset = true;
  without.P_camera_time_offset = 0.0;
  CHECK_THROWS_AS(State(without), std::invalid_argument);
}

TEST_CASE("the capture-time Jacobian is the pose's rate of change [w_I; v_G_I]", "[camera_time_offset][jacobian]") {
  // The pose at key + dt, propagated with the readings at the key, against
  // J dt in the clone's error coordinates (right rotation, additive position).
  const ImuState x = movingImu();
  const Vec3 g_G(0.0, 0.0, -9.81);
  const Vec3 w_m(0.05, -0.1, 0.8), a_m(0.3, -0.2, 9.7);
  const Vec3 w_I = w_m - x.b_g;
  const auto f = [&](const VecX& dt) -> VecX {
    return boxminus(integrateImuStep(x, w_I, a_m - x.b_a, dt(0), g_G).pose(), x.pose());
  };
  const MatX numeric = test::numericalJacobian(f, 1, 1e-5);
  test::requireJacobianNear(captureTimeJacobian(w_I, x.v_G_I), numeric, 1e-7, 1e-6, "d pose / d t_d");

  // Through the projection: the MSCKF sees a feature move as H_clone J dt_d.
  const Pose T_I_C(Exp(Vec3(-1.5, 0.0, -1.5)), Vec3(0.1, 0.0, 0.2));
  const Vec3 p_G_f = (x.pose() * T_I_C) * Vec3(0.4, -0.3, 5.0);
  Mat26 H_clone;
  projectIntoClone(x.pose(), T_I_C, p_G_f, &H_clone);
  const auto project = [&](const VecX& dt) -> VecX {
    return projectIntoClone(integrateImuStep(x, w_I, a_m - x.b_a, dt(0), g_G).pose(), T_I_C, p_G_f);
  };
  test::requireJacobianNear(H_clone * captureTimeJacobian(w_I, x.v_G_I), test::numericalJacobian(project, 1, 1e-5),
                            1e-7, 1e-6, "d projection / d t_d");
}

TEST_CASE("a camera clone's covariance is that of the IMU pose plus J dt_d", "[camera_time_offset][state]") {
  std::mt19937 rng(3);
  State state(initWithTimeOffset(true));
  correlate(state, rng);
  const MatX P = state.covariance();
  const int n = state.dim();
  const int td = state.cameraTimeOffsetBlock().offset;
  const Vec6 J = (Vec6() << 0.1, -0.05, 0.6, 1.2, -0.3, 0.02).finished();
  const TimeNs t = state.augmentClone(J);
  CHECK(state.clone(t).d_capture_d_time_offset == J);
  // The clone = A x with A = [I_6 at the pose, J at t_d]: P_new = [I; A] P [I; A]^T.
  MatX A = MatX::Zero(n + 6, n);
  A.topRows(n).setIdentity();
  A.block(n, State::imuPoseBlock().offset, 6, 6).setIdentity();
  A.block(n, td, 6, 1) = J;
  const MatX expected = A * P * A.transpose();
  CHECK((state.covariance() - expected).cwiseAbs().maxCoeff() < 1e-15);
  CHECK(state.covariance() == state.covariance().transpose());
  // Exactly the map: u^T (clone - pose - J t_d) = 0, so P is singular along
  // [-u at the pose, -J^T u at t_d, u at the clone].
  const Vec6 u(0.3, -0.2, 0.5, 1.0, 0.1, -0.7);
  VecX v = VecX::Zero(n + 6);
  v.head(6) = -u;
  v(td) = -J.dot(u);
  v.tail(6) = u;
  CHECK(v.dot(state.covariance() * v) < 1e-14);
}

TEST_CASE("updates of the pose at the key subtract J dt_d from camera clones", "[camera_time_offset][jacobian]") {
  std::mt19937 rng(5);
  State state(initWithTimeOffset(false));
  correlate(state, rng);
  const Vec6 J0 = (Vec6() << 0.02, 0.01, 0.4, 0.9, 0.2, 0.0).finished();
  const TimeNs t0 = state.augmentClone(J0);
  ImuState later = state.imu();
  later.p_G_I += Vec3(0.5, 0.1, 0.0);
  state.applyImuPropagation(state.timeNs() + 100'000'000, later, Mat15::Identity(), Mat15::Identity() * 1e-4,
                            Vec5::Zero());
  const TimeNs t_wheel = state.augmentClone();  // a wheel keyframe: no J
  const Vec6 J1 = (Vec6() << -0.03, 0.0, 0.3, 1.0, -0.1, 0.01).finished();
  later.p_G_I += Vec3(0.3, 0.0, 0.0);
  state.applyImuPropagation(state.timeNs() + 100'000'000, later, Mat15::Identity(), Mat15::Identity() * 1e-4,
                            Vec5::Zero());
  const TimeNs t1 = state.augmentClone(J1);

  // h = the relative position of the poses at the keys of clones 0 and 1, and
  // the position of the wheel clone: the pose at a key is the clone [-] J dt_d.
  const std::vector<TimeNs> keys = {t0, t_wheel, t1};
  const auto h = [&](const State& s) -> VecX {
    const double dt_d = s.cameraTimeOffset() - state.cameraTimeOffset();
    std::vector<Pose> at_key;
    for (TimeNs k : keys) {
      const Clone& c = s.clone(k);
      at_key.push_back(boxplus(c.T_G_I, Vec6(-c.d_capture_d_time_offset * dt_d)));
    }
    VecX out(6);
    out << at_key[0].R.transpose() * (at_key[2].p - at_key[0].p), at_key[1].p;
    return out;
  };
  const auto f = [&](const VecX& dx) -> VecX { return h(boxplus(state, dx)) - h(state); };
  const MatX H_full = test::numericalJacobian(f, state.dim());
  // Compact H over the clone blocks as an updater builds it, without t_d.
  std::vector<StateBlock> blocks;
  for (TimeNs k : keys) blocks.push_back(state.cloneBlock(k));
  MatX H(6, 18);
  for (int i = 0; i < 3; ++i) H.middleCols(6 * i, 6) = H_full.middleCols(blocks[i].offset, 6);
  addKeyTimeColumn(state, H, blocks);
  REQUIRE(blocks.size() == 4);
  CHECK(blocks.back().offset == state.cameraTimeOffsetBlock().offset);
  test::requireJacobianNear(H.rightCols(1), H_full.col(state.cameraTimeOffsetBlock().offset), 1e-7, 1e-6,
                            "d h / d t_d");

  // Only wheel clones, or no t_d in the state: nothing added.
  std::vector<StateBlock> wheel_only = {state.cloneBlock(t_wheel)};
  MatX H_wheel = MatX::Ones(3, 6);
  addKeyTimeColumn(state, H_wheel, wheel_only);
  CHECK(H_wheel.cols() == 6);
  CHECK(wheel_only.size() == 1);
}

TEST_CASE("the capture Jacobian's gyro rate: the mean over the window, else the reading at the key",
          "[camera_time_offset]") {
  // 100 Hz, the rate ramping on z and a +-0.05 rad/s alternating noise on x.
  std::vector<ImuSample> samples;
  for (int k = 0; k <= 100; ++k) {
    ImuSample s;
    s.t_ns = fromSeconds(0.01 * k);
    s.w_m = Vec3(k % 2 == 0 ? 0.05 : -0.05, 0.0, 0.01 * k);
    samples.push_back(s);
  }
  const TimeNs t = fromSeconds(0.5);
  // Window 0: the reading at the key (interpolated between 0.50 and 0.51 s at 0.505 s).
  CHECK(gyroRateAround(samples, t, 0.0).isApprox(samples[50].w_m, 1e-12));
  const Vec3 between = gyroRateAround(samples, fromSeconds(0.505), 0.0);
  CHECK(between.x() == Approx(0.0).margin(1e-12));
  CHECK(between.z() == Approx(0.505).epsilon(1e-12));
  // 0.1 s: the 11 samples 0.45-0.55 s; the ramp averages to its middle, the noise to 1/11 of it.
  const Vec3 mean = gyroRateAround(samples, t, 0.1);
  CHECK(mean.z() == Approx(0.5).epsilon(1e-12));
  CHECK(std::abs(mean.x()) == Approx(0.05 / 11.0).epsilon(1e-9));
  // At the end of the buffer only the samples before it count.
  CHECK(gyroRateAround(samples, fromSeconds(1.0), 0.1).z() == Approx(0.975).epsilon(1e-12));
  // No sample within the window (a gap): the reading at the key.
  CHECK(gyroRateAround(samples, fromSeconds(2.0), 0.1).isApprox(imuSampleAt(samples, fromSeconds(2.0)).w_m, 1e-12));
  CHECK_THROWS_AS(gyroRateAround({}, t, 0.1), std::invalid_argument);
  // The window is complete once a sample reaches t + window / 2.
  CHECK(rateWindowComplete(samples, fromSeconds(0.95), 0.1));
  CHECK_FALSE(rateWindowComplete(samples, fromSeconds(0.96), 0.1));
  CHECK(rateWindowComplete(samples, fromSeconds(1.0), 0.0));
  CHECK_FALSE(rateWindowComplete({}, t, 0.0));
}
