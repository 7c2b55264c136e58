#include <catch2/catch.hpp>

#include <random>
#include <string>
#include <utility>

#include "core/icr_model.h"
#include "core/so3.h"
#include "filter/odometry_updater.h"
#include "filter/state.h"
#include "support/filter_config.h"

using namespace skidvio;

namespace {

const Xi kXi = (Xi() << 0.01, 0.30, -0.30, 0.97, 0.96).finished();
const Pose kT_I_O(Mat3::Identity(), Vec3(-0.05, 0.0, -0.20));

// Wheel samples at 100 Hz with constant speeds over [0, t_end].
std::vector<WheelSample> constantWheels(double t_end_s, double o_l, double o_r) {
  std::vector<WheelSample> w;
  for (int i = 0; i <= static_cast<int>(t_end_s * 100.0 + 0.5); ++i) w.push_back({fromSeconds(0.01 * i), o_l, o_r});
  return w;
}

// O at G's origin, level, xi = kXi, with isotropic IMU and xi variances, and
// one clone at t = 0.
State levelStateWithClone(double var_imu, double var_xi) {
  StateInit init;
  init.imu.R_G_I = Mat3::Identity();
  init.imu.p_G_I = kT_I_O.p;
  init.P_imu = Mat15::Identity() * var_imu;
  init.xi = kXi;
  init.P_xi = Mat5::Identity() * var_xi;
  State s(init);
  s.augmentClone();
  return s;
}

// A state with clones at 0, 0.2, ..., n*0.2 s on a straight line along x at
// `speed_clones` m/s (O's path), IMU poses through T_I_O.
State straightLineState(int n, double speed_clones) {
  State s = levelStateWithClone(1e-4, 1e-4);
  for (int k = 1; k <= n; ++k) {
    ImuState x = s.imu();
    x.p_G_I = kT_I_O.p + Vec3(speed_clones * 0.2 * k, 0.0, 0.0);
    s.applyImuPropagation(fromSeconds(0.2 * k), x, Mat15::Identity(), Mat15::Identity() * 1e-6, Vec5::Zero());
    s.augmentClone();
  }
  return s;
}

}  // namespace

TEST_CASE("odometry update: xi release is not re-applied while the gate keeps failing", "[odometry]") {
  // The wheels say 1 m/s, the clones 0.5 m/s: no xi release can explain it.
  const int n = 8;
  State s = straightLineState(n, 0.5);
  const PlanarVelocity v = icrVelocity(kXi, 1.0, 1.0);
  const std::vector<WheelSample> wheels = constantWheels(0.2 * n, 1.0 / v(0), 1.0 / v(0));
  OdometryUpdateOptions o;
  o.release_xi_after_rejections = 3;
  OdometryUpdater updater(o, kT_I_O);
  const double var_xi_before = s.covarianceOf({State::xiBlock()}).trace();
  for (int k = 1; k <= n; ++k) {
    const OdometryUpdateStats st = updater.update(s, wheels, fromSeconds(0.2 * (k - 1)), fromSeconds(0.2 * k));
    CHECK(st.outcome == OdometryUpdateOutcome::kGatedOut);
  }
  // Before the fix every rejection from the third on added xi_release_sigma^2.
  CHECK(s.covarianceOf({State::xiBlock()}).trace() <= var_xi_before + 1e-12);
}

TEST_CASE("odometry update with FEJ gains no information along the global yaw direction", "[odometry]") {
  // Two clones on an arc; the current estimates are moved away from the first
  // estimates (as earlier updates do). Global yaw about G's z at the first
  // estimates, N = [R_k^T e3; e3 x p_k] per clone, must stay unobserved: the
  // update must not change N^T P^-1 N restricted to the clones and xi.
  State s = levelStateWithClone(1e-2, 1e-4);
  const double o_l = 0.5, o_r = 0.8;
  const std::vector<WheelSample> wheels = constantWheels(0.5, o_l, o_r);
  const OdometryIncrement inc = preintegrateWheels(wheels, 0, fromSeconds(0.5), kXi, OdometryNoise());
  const Pose T_G_I1 = s.imu().pose() * kT_I_O * inc.T_Ob_Oe * kT_I_O.inverse();
  ImuState x = s.imu();
  x.R_G_I = T_G_I1.R;
  x.p_G_I = T_G_I1.p;
  s.applyImuPropagation(fromSeconds(0.5), x, Mat15::Identity(), Mat15::Identity() * 1e-1, Vec5::Zero());
  s.augmentClone();
  // Move the current estimate of clone 0 (not its first estimate) with a
  // position measurement on it.
  const Clone c0 = s.clone(0);
  const Vec6 r = (Vec6() << 0.02, -0.01, 0.03, 0.03, -0.04, 0.02).finished();
  s.update(MatX::Identity(6, 6), {c0.block()}, r, MatX::Identity(6, 6) * 1e-4);
  const Pose& T_c1 = s.clone(fromSeconds(0.5)).T_G_I;
  const Pose& T_c1_fej = s.clone(fromSeconds(0.5)).T_G_I_fej;
  // The clones moved differently: their relative pose is not the first estimates' one.
  REQUIRE(boxminus(s.clone(0).T_G_I.inverse() * T_c1, s.clone(0).T_G_I_fej.inverse() * T_c1_fej).norm() > 0.01);

  auto yaw_information = [&](const State& st) {
    const Clone& a = st.clone(0);
    const Clone& b = st.clone(fromSeconds(0.5));
    const std::vector<StateBlock> blocks = {a.block(), b.block(), State::xiBlock()};
    VecX N = VecX::Zero(17);
    const Vec3 e3 = Vec3::UnitZ();
    N.segment<3>(0) = a.T_G_I_fej.R.transpose() * e3;
    N.segment<3>(3) = e3.cross(a.T_G_I_fej.p);
    N.segment<3>(6) = b.T_G_I_fej.R.transpose() * e3;
    N.segment<3>(9) = e3.cross(b.T_G_I_fej.p);
    const MatX P = st.covarianceOf(blocks);
    return N.dot(P.ldlt().solve(N));
  };
  const double info_before = yaw_information(s);
  OdometryUpdateOptions o;
  o.use_fej = true;
  o.chi2_multiplier = 1e6;  // this test is about the Jacobians, not the gate
  o.release_xi_after_rejections = 0;
  OdometryUpdater updater(o, kT_I_O);
  const OdometryUpdateStats st = updater.update(s, wheels, 0, fromSeconds(0.5));
  REQUIRE(st.outcome == OdometryUpdateOutcome::kApplied);
  CHECK(yaw_information(s) == Approx(info_before).epsilon(1e-6));
}

TEST_CASE("odometry update: wheel noise on a straight line does not inflate dY", "[odometry]") {
  // Straight driving carries no information on dY = Y_l - Y_r (no yaw). The
  // wheel yaw is noise / dY; a dY column proportional to it regresses the
  // noise and shrinks 1/dY (errors in variables: on the 630 m paper loop dY
  // grew from 0.6 m to 1.3 m in 10 s of driving). With the denoised Jacobian
  // the dY column follows the clones' yaw (zero here) and dY stays.
  const int n = 60;
  State s = straightLineState(n, 1.0);
  const PlanarVelocity v = icrVelocity(kXi, 1.0, 1.0);
  std::mt19937 rng(7);
  OdometryUpdateOptions o;
  o.noise.speed_density = 0.005;  // per sample 0.05 m/s at 100 Hz, as config/sim_robot.yaml
  std::normal_distribution<double> noise(0.0, o.noise.speed_density * std::sqrt(100.0));
  std::vector<WheelSample> wheels = constantWheels(0.2 * n, 1.0 / v(0), 1.0 / v(0));
  for (WheelSample& w : wheels) {
    w.v_left += noise(rng);
    w.v_right += noise(rng);
  }
  o.release_xi_after_rejections = 0;
  OdometryUpdater updater(o, kT_I_O);
  const double dY_true = kXi(XiIndex::Y_l) - kXi(XiIndex::Y_r);
  for (int k = 1; k <= n; ++k) updater.update(s, wheels, fromSeconds(0.2 * (k - 1)), fromSeconds(0.2 * k));
  const double dY = s.xi()(XiIndex::Y_l) - s.xi()(XiIndex::Y_r);
  // Prior sigma of dY 0.014 m. Before the fix dY grew by 0.024 m here, with it 0.002 m.
  CHECK(std::abs(dY - dY_true) < 0.01);
}

namespace {

// xi error after driving a gentle constant arc for n intervals of 0.2 s with
// noisy wheels (0.05 m/s per sample at 100 Hz), clones exactly on the true
// arc and nearly certain, a window of two clones (older ones marginalized).
Vec5 xiErrorAfterGentleArc(bool denoised_jacobian, int n) {
  const double o_l = 1.0, o_r = 1.02;  // ~0.03 rad/s: noise-dominated wheel yaw per interval
  const PlanarVelocity vel = icrVelocity(kXi, o_l, o_r);
  auto T_G_O = [&](double t) {
    const double yaw = vel(2) * t;
    const Vec2 p = arcMatrix(yaw) * vel.head<2>() * t;
    return Pose(Mat3(Eigen::AngleAxisd(yaw, Vec3::UnitZ())), Vec3(p.x(), p.y(), 0.0));
  };
  const Pose T_O_I = kT_I_O.inverse();
  StateInit init;
  init.imu.R_G_I = (T_G_O(0.0) * T_O_I).R;
  init.imu.p_G_I = (T_G_O(0.0) * T_O_I).p;
  init.P_imu = Mat15::Identity() * 1e-10;
  init.xi = differentialDriveXi(0.6);
  init.P_xi = (Vec5() << 0.05, 0.1, 0.1, 0.1, 0.1).finished().array().square().matrix().asDiagonal();
  State s(init);
  s.augmentClone();

  OdometryUpdateOptions o;
  o.noise.speed_density = 0.005;
  o.chi2_multiplier = 1e6;  // about the Jacobian, not the gate
  o.release_xi_after_rejections = 0;
  o.denoised_xi_jacobian = denoised_jacobian;
  OdometryUpdater updater(o, kT_I_O);
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, o.noise.speed_density * std::sqrt(100.0));
  std::vector<WheelSample> wheels = constantWheels(0.2 * n, o_l, o_r);
  for (WheelSample& w : wheels) {
    w.v_left += noise(rng);
    w.v_right += noise(rng);
  }
  for (int k = 1; k <= n; ++k) {
    ImuState x = s.imu();
    const Pose T_G_I = T_G_O(0.2 * k) * T_O_I;
    x.R_G_I = T_G_I.R;
    x.p_G_I = T_G_I.p;
    s.applyImuPropagation(fromSeconds(0.2 * k), x, Mat15::Identity(), Mat15::Identity() * 1e-12, Vec5::Zero());
    s.augmentClone();
    updater.update(s, wheels, fromSeconds(0.2 * (k - 1)), fromSeconds(0.2 * k));
    s.marginalizeClone(fromSeconds(0.2 * (k - 1)));
  }
  return s.xi() - kXi;
}

}  // namespace

TEST_CASE("odometry update: wheel noise on a gentle arc does not bias xi (denoised Jacobian)", "[odometry]") {
  // 300 intervals = 60 s of driving at 0.03 rad/s. The wheel yaw of an
  // interval (~6e-3 rad) is about its noise (~5e-3 rad): with the Jacobian at
  // the noisy samples the filter takes the noise for excitation and dY
  // grows without bound (measured: dY +1.85 m here; denoised: +0.002 m).
  const Vec5 err = xiErrorAfterGentleArc(true, 300);
  const Vec5 err_noisy = xiErrorAfterGentleArc(false, 300);
  INFO("denoised error " << err.transpose() << "\nnoisy-Jacobian error " << err_noisy.transpose());
  const double dY_err = err(XiIndex::Y_l) - err(XiIndex::Y_r);
  const double dY_err_noisy = err_noisy(XiIndex::Y_l) - err_noisy(XiIndex::Y_r);
  CHECK(std::abs(dY_err) < 0.05);
  CHECK(std::abs(err(XiIndex::X_v)) < 0.03);
  CHECK(std::abs(dY_err_noisy) > 3.0 * std::abs(dY_err));
}

TEST_CASE("odometry update: the roll/pitch floor of an IMU-gap interval only ever loosens the tilt", "[odometry][imu_gap]") {
  // Two clones 1 m apart (0.5 m/s for 2 s) whose relative attitude the
  // propagation left very uncertain, as across an IMU gap (0.1 rad).
  State base = levelStateWithClone(1e-4, 1e-6);
  ImuState x = base.imu();
  x.p_G_I = kT_I_O.p + Vec3(1.0, 0.0, 0.0);
  Mat15 Qd = Mat15::Identity() * 1e-6;
  Qd.topLeftCorner<3, 3>() = Mat3::Identity() * 1e-2;
  base.applyImuPropagation(fromSeconds(2.0), x, Mat15::Identity(), Qd, Vec5::Zero());
  base.augmentClone();
  const PlanarVelocity v = icrVelocity(kXi, 1.0, 1.0);
  const std::vector<WheelSample> wheels = constantWheels(2.0, 0.5 / v(0), 0.5 / v(0));
  // Roll and pitch variance of the second clone after the update with a floor.
  const auto tiltVarianceAfter = [&](double floor) {
    State s = base;
    OdometryUpdater updater(OdometryUpdateOptions{}, kT_I_O);
    const OdometryUpdateStats st = updater.update(s, wheels, 0, fromSeconds(2.0), floor);
    REQUIRE(st.outcome == OdometryUpdateOutcome::kApplied);
    const MatX P = s.covarianceOf({s.clone(fromSeconds(2.0)).block()});
    return Vec2(P(0, 0), P(1, 1));
  };
  const Vec2 ordinary = tiltVarianceAfter(0.0);
  // The ordinary roughness (0.005 rad/sqrt(m)) pins the relative tilt to
  // about 0.005 rad: the clone's tilt variance falls to ~1e-4 + 2.5e-5.
  CHECK(ordinary.maxCoeff() < 2e-4);
  // A floor below the configured roughness changes nothing.
  CHECK((tiltVarianceAfter(0.001) - ordinary).cwiseAbs().maxCoeff() < 1e-15);
  // 0.02 rad/sqrt(m) over 1 m: the relative tilt may be ~0.02 rad, so the
  // roll keeps 1 / (1 / 0.0101 + 1 / (1e-4 + 4e-4)) = 4.8e-4; the pitch a
  // little less (the z roughness over the 1 m lever also measures it).
  const Vec2 gap = tiltVarianceAfter(0.02);
  INFO("tilt variances: ordinary " << ordinary.transpose() << ", floor 0.02 " << gap.transpose());
  CHECK(gap(0) > 4.5e-4);
  CHECK(gap(0) < 5.0e-4);
  CHECK(gap(1) > 3.0 * ordinary(1));
  CHECK(gap(1) < gap(0));
}

namespace {

// The alphas after 60 intervals (12 s) straight at 1 m/s with wheels 4x
// noisier than the simulated robot's, the odometry options from the config
// with `overrides`.
Xi xiAfterNoisyStraight(std::vector<std::string> overrides) {
  overrides.push_back("filter.odometry.release_xi_after_rejections=0");
  overrides.push_back("wheels.speed_noise_density=0.02");
  const OdometryUpdateOptions o = test::filterConfigWith(overrides).filter.odometry;
  const int n = 60;
  State s = straightLineState(n, 1.0);
  const PlanarVelocity v = icrVelocity(kXi, 1.0, 1.0);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, o.noise.speed_density * std::sqrt(100.0));
  std::vector<WheelSample> wheels = constantWheels(0.2 * n, 1.0 / v(0), 1.0 / v(0));
  for (WheelSample& w : wheels) {
    w.v_left += noise(rng);
    w.v_right += noise(rng);
  }
  OdometryUpdater updater(o, kT_I_O);
  for (int k = 1; k <= n; ++k) updater.update(s, wheels, fromSeconds(0.2 * (k - 1)), fromSeconds(0.2 * k));
  return s.xi();
}

Vec2 alphasAfterNoisyStraight(std::vector<std::string> overrides) {
  return xiAfterNoisyStraight(std::move(overrides)).segment<2>(XiIndex::alpha_l);
}

}  // namespace

TEST_CASE("filter.odometry.common_mode_bias_compensation keeps the alphas from shrinking, with the denoised Jacobian only",
          "[odometry][config][keys]") {
  const Vec2 compensated = alphasAfterNoisyStraight({});
  const Vec2 plain = alphasAfterNoisyStraight({"filter.odometry.common_mode_bias_compensation=false"});
  INFO("true alphas " << kXi.segment<2>(XiIndex::alpha_l).transpose() << ", compensated " << compensated.transpose() << ", not " << plain.transpose());
  CHECK((compensated - plain).minCoeff() > 5e-4);  // without it both alphas shrink further
  // Without the denoised Jacobian the compensation does nothing.
  const std::string noisy = "filter.odometry.denoised_xi_jacobian=false";
  CHECK(alphasAfterNoisyStraight({noisy}) == alphasAfterNoisyStraight({noisy, "filter.odometry.common_mode_bias_compensation=false"}));
}

TEST_CASE("filter.odometry.yaw_target_bias_compensation moves the ICR positions, with the denoised Jacobian only",
          "[odometry][config][keys]") {
  // The clones' yaw is uncertain (their rotation variance 1e-4 rad^2), so the
  // yaw target of the denoised Jacobian has an error the residual shares: the
  // correction acts on Y_l, Y_r (yaw_target_bias_test.cpp measures its size).
  const Xi compensated = xiAfterNoisyStraight({"filter.odometry.yaw_target_bias_compensation=true"});
  const Xi plain = xiAfterNoisyStraight({});  // off by default
  INFO("compensated " << compensated.transpose() << ", not " << plain.transpose());
  // Against the shrinking of |Y_l|, |Y_r| that the target's noise gives.
  CHECK(compensated(XiIndex::Y_l) - plain(XiIndex::Y_l) > 1e-6);
  CHECK(compensated(XiIndex::Y_r) - plain(XiIndex::Y_r) < -1e-6);
  const std::string noisy = "filter.odometry.denoised_xi_jacobian=false";
  CHECK(xiAfterNoisyStraight({noisy}) == xiAfterNoisyStraight({noisy, "filter.odometry.yaw_target_bias_compensation=true"}));
}
