#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

#include "core/so3.h"
#include "filter/manifold_anchor.h"
#include "filter/manifold_residual.h"
#include "filter/manifold_surface.h"
#include "filter/manifold_updater.h"
#include "filter/state.h"
#include "support/numerical_jacobian.h"

using namespace skidvio;
using skidvio::test::numericalJacobian;
using skidvio::test::requireJacobianNear;

namespace {

/// A curved, tilted surface (a in 1/m, b slope, c m).
Vec6 someSurface() { return (Vec6() << 0.04, -0.015, 0.025, 0.12, -0.08, 0.05).finished(); }

ManifoldAnchor someAnchor() {
  ManifoldAnchor a;
  a.p_G_A = Vec3(3.0, -2.0, 0.7);
  return a;
}

/// An odometer frame that is neither at the IMU nor aligned with it.
Pose someImuToOdometer() { return Pose(Exp(Vec3(0.05, -0.1, 0.3)), Vec3(0.2, -0.05, -0.35)); }

/// The pose T_G_O standing on the surface at anchor coordinates s, with its z
/// axis along the surface normal and heading `yaw` about that normal.
Pose poseOnSurface(const Vec6& m, const ManifoldAnchor& anchor, const Vec2& s, double yaw) {
  const Vec3 g = manifoldGradient(m, s);
  const Mat3 R_tilt = Quat::FromTwoVectors(Vec3::UnitZ(), g.normalized()).toRotationMatrix();
  const Vec3 q(s.x(), s.y(), manifoldHeight(m, s));
  return Pose(R_tilt * Exp(Vec3(0.0, 0.0, yaw)), anchor.p_G_A + q);
}

/// Height of the surface (m, anchor) at a point (x, y) of G.
double heightInG(const Vec6& m, const ManifoldAnchor& anchor, const Vec2& xy_G) {
  return anchor.p_G_A.z() + manifoldHeight(m, xy_G - anchor.p_G_A.head<2>());
}

/// The Jacobians of manifoldResidual against central differences, the clone
/// perturbed through its boxplus and m additively.
void checkResidualJacobians(const Pose& T_G_I, const Pose& T_I_O, const Vec6& m, const ManifoldAnchor& anchor,
                            const char* what) {
  const ManifoldResidual res = manifoldResidual(T_G_I, T_I_O, m, anchor);
  const auto f_clone = [&](const VecX& d) -> VecX {
    return manifoldResidual(boxplus(T_G_I, Vec6(d)), T_I_O, m, anchor, false).r - res.r;
  };
  const auto f_m = [&](const VecX& d) -> VecX {
    return manifoldResidual(T_G_I, T_I_O, m + Vec6(d), anchor, false).r - res.r;
  };
  INFO(what);
  requireJacobianNear(res.H_clone, numericalJacobian(f_clone, 6), 1e-7, 1e-6, "d r / d clone");
  requireJacobianNear(res.H_m, numericalJacobian(f_m, 6), 1e-7, 1e-6, "d r / d m");
}

/// Variance of the odometer origin's height and of the odometer's tilt
/// (sum of the roll and pitch variances, rad^2) of a clone.
void odometerVariances(const State& state, TimeNs t, const Pose& T_I_O, double& var_z, double& var_tilt) {
  const Clone& c = state.clone(t);
  const MatX P = state.covarianceOf({c.block()});
  // dp_G_O = dp - R_G_I [p_I_O]x dtheta,  phi_O = R_O_I dtheta.
  Mat36 J_p;
  J_p << -c.T_G_I.R * skew(T_I_O.p), Mat3::Identity();
  var_z = (J_p * P * J_p.transpose())(2, 2);
  const Mat3 R_O_I = T_I_O.R.transpose();
  const Mat3 P_phi = R_O_I * P.topLeftCorner<3, 3>() * R_O_I.transpose();
  var_tilt = P_phi(0, 0) + P_phi(1, 1);
}

/// Angle between the z axes of two poses, rad.
double tiltBetween(const Pose& a, const Pose& b) {
  return std::acos(std::min(1.0, a.R.col(2).dot(b.R.col(2))));
}

/// A state with the manifold, its IMU at `T_G_I`.
StateInit manifoldStateInit(const Pose& T_G_I, const ManifoldPrior& prior) {
  StateInit init;
  init.t_ns = 0;
  init.imu.R_G_I = T_G_I.R;
  init.imu.p_G_I = T_G_I.p;
  init.P_imu = Mat15::Identity() * 1e-2;
  init.xi = (Vec5() << 0.0, 0.28, -0.28, 1.0, 1.0).finished();
  init.P_xi = Mat5::Identity() * 1e-4;
  init.use_manifold = true;
  init.m = prior.m;
  init.P_m = prior.P_m;
  return init;
}

/// Moves the IMU to the pose T_G_I at t_ns with a fresh pose error of
/// covariance diag(sigma_rot^2, sigma_pos^2), independent of everything else
/// (Phi = 0 on the pose block), and clones it.
void cloneAt(State& state, TimeNs t_ns, const Pose& T_G_I, double sigma_rot, double sigma_pos) {
  ImuState next = state.imu();
  next.R_G_I = T_G_I.R;
  next.p_G_I = T_G_I.p;
  Mat15 Phi = Mat15::Identity();
  Phi.topLeftCorner<6, 6>().setZero();
  Mat15 Qd = Mat15::Zero();
  Qd.diagonal().head<3>().setConstant(sigma_rot * sigma_rot);
  Qd.diagonal().segment<3>(3).setConstant(sigma_pos * sigma_pos);
  state.applyImuPropagation(t_ns, next, Phi, Qd, Vec5::Zero());
  state.augmentClone();
}

/// Diagonal healthy, and the covariance of [xi, m, clones] positive definite
/// (the whole P is singular right after a clone: the clone IS the IMU pose).
bool healthyWithoutImu(const State& state) {
  if (!state.checkHealth().ok()) return false;
  std::vector<StateBlock> blocks = {State::xiBlock(), state.manifoldBlock()};
  for (const auto& kv : state.clones()) blocks.push_back(kv.second.block());
  return Eigen::LLT<MatX>(state.covarianceOf(blocks)).info() == Eigen::Success;
}

Vec3 normalVector(std::mt19937& rng, double sigma) {
  std::normal_distribution<double> g(0.0, sigma);
  return Vec3(g(rng), g(rng), g(rng));
}

}  // namespace

TEST_CASE("manifold surface: value, height and gradient agree with the quadratic", "[manifold]") {
  const Vec6 m = someSurface();
  const Vec2 s(1.5, -2.5);
  const double u = s.x(), v = s.y();
  const double expected_value = 0.5 * (0.04 * u * u - 2.0 * 0.015 * u * v + 0.025 * v * v) + 0.12 * u - 0.08 * v +
                                0.3 + 0.05;
  CHECK(manifoldValue(m, Vec3(u, v, 0.3)) == Approx(expected_value).margin(1e-14));
  // The height is where the value is zero.
  CHECK(std::abs(manifoldValue(m, Vec3(u, v, manifoldHeight(m, s)))) < 1e-14);
  // The value is the vertical distance above the surface.
  CHECK(manifoldValue(m, Vec3(u, v, manifoldHeight(m, s) + 0.7)) == Approx(0.7).margin(1e-14));

  Mat13 d_q;
  Mat16 d_m;
  Mat32 dg_ds;
  Mat36 dg_dm;
  const Vec3 q(u, v, 0.3);
  manifoldValue(m, q, &d_q, &d_m);
  const Vec3 g = manifoldGradient(m, s, &dg_ds, &dg_dm);
  CHECK((d_q.transpose() - g).norm() < 1e-15);  // the gradient is d M / d q
  requireJacobianNear(d_q, numericalJacobian([&](const VecX& d) {
                        return VecX::Constant(1, manifoldValue(m, q + Vec3(d)) - manifoldValue(m, q));
                      }, 3), 1e-9, 1e-8, "d M / d q");
  requireJacobianNear(d_m, numericalJacobian([&](const VecX& d) {
                        return VecX::Constant(1, manifoldValue(m + Vec6(d), q) - manifoldValue(m, q));
                      }, 6), 1e-9, 1e-8, "d M / d m");
  requireJacobianNear(dg_ds, numericalJacobian([&](const VecX& d) -> VecX {
                        return manifoldGradient(m, s + Vec2(d)) - g;
                      }, 2), 1e-9, 1e-8, "d g / d s");
  requireJacobianNear(dg_dm, numericalJacobian([&](const VecX& d) -> VecX {
                        return manifoldGradient(m + Vec6(d), s) - g;
                      }, 6), 1e-9, 1e-8, "d g / d m");
}

TEST_CASE("manifold residual is zero on the surface with the normal aligned, and measures offsets", "[manifold]") {
  const Vec6 m = someSurface();
  const ManifoldAnchor anchor = someAnchor();
  const Pose T_I_O = someImuToOdometer();
  for (const Vec2& s : {Vec2(0.0, 0.0), Vec2(1.2, -0.7), Vec2(-3.0, 4.0), Vec2(25.0, -18.0)}) {
    const Pose T_G_O = poseOnSurface(m, anchor, s, 0.9);
    const Pose T_G_I = T_G_O * T_I_O.inverse();
    CHECK(manifoldResidual(T_G_I, T_I_O, m, anchor, false).r.norm() < 1e-12);

    // 0.3 m above the surface: r_p = 0.3 exactly, the normal rows unchanged.
    const Pose lifted(T_G_O.R, T_G_O.p + Vec3(0.0, 0.0, 0.3));
    const Vec3 r_lift = manifoldResidual(lifted * T_I_O.inverse(), T_I_O, m, anchor, false).r;
    CHECK(r_lift(ManifoldRow::kPosition) == Approx(0.3).margin(1e-12));
    CHECK(r_lift.segment<2>(ManifoldRow::kNormal).norm() < 1e-12);

    // Tilted by 0.05 rad about the horizontal axis k perpendicular to the
    // normal: the normal rows show sin(0.05), whatever the slope.
    const Vec3 g_hat = manifoldGradient(m, s).normalized();
    const Vec3 k = Vec3::UnitZ().cross(g_hat).normalized();
    const Pose tilted(Exp(0.05 * k) * T_G_O.R, T_G_O.p);
    const Vec3 r_tilt = manifoldResidual(tilted * T_I_O.inverse(), T_I_O, m, anchor, false).r;
    CHECK(r_tilt(ManifoldRow::kPosition) == Approx(0.0).margin(1e-12));
    CHECK(r_tilt.segment<2>(ManifoldRow::kNormal).norm() == Approx(std::sin(0.05)).epsilon(1e-9));
    // About the uphill axis k2 = g_hat x k (not horizontal on a slope): the
    // first two rows of the cross product see sin(0.05) |k2_xy| = sin(0.05) g_hat_z.
    const Vec3 k2 = g_hat.cross(k);
    const Pose pitched(Exp(0.05 * k2) * T_G_O.R, T_G_O.p);
    const Vec3 r_pitch = manifoldResidual(pitched * T_I_O.inverse(), T_I_O, m, anchor, false).r;
    CHECK(r_pitch.segment<2>(ManifoldRow::kNormal).norm() == Approx(std::sin(0.05) * g_hat.z()).epsilon(1e-9));
  }
}

TEST_CASE("manifold residual Jacobians match numerical differentiation", "[manifold]") {
  const Pose T_I_O = someImuToOdometer();
  const ManifoldAnchor anchor = someAnchor();
  const Vec6 m = someSurface();
  // Ordinary: near the anchor, slightly off the surface and tilted against the normal.
  {
    const Pose T_G_O = poseOnSurface(m, anchor, Vec2(0.8, -1.1), 0.4);
    const Pose off(Exp(Vec3(0.03, -0.02, 0.0)) * T_G_O.R, T_G_O.p + Vec3(0.0, 0.0, 0.04));
    checkResidualJacobians(off * T_I_O.inverse(), T_I_O, m, anchor, "ordinary");
  }
  // On the surface, zero residual.
  checkResidualJacobians(poseOnSurface(m, anchor, Vec2(0.8, -1.1), 0.4) * T_I_O.inverse(), T_I_O, m, anchor,
                         "on the surface");
  // A strongly tilted robot (35 deg roll, any heading) on a steep plane.
  {
    const Vec6 steep = (Vec6() << 0.0, 0.0, 0.0, 0.0, -0.7, 0.0).finished();
    const Pose T_G_O(Exp(Vec3(0.0, 0.0, 2.5)) * Exp(Vec3(0.61, 0.0, 0.0)), anchor.p_G_A + Vec3(0.3, 0.5, 0.35));
    checkResidualJacobians(T_G_O * T_I_O.inverse(), T_I_O, steep, anchor, "tilted robot");
  }
  // Far from the anchor (the quadratic terms dominate d r / d m).
  {
    const Pose T_G_O = poseOnSurface(m, anchor, Vec2(40.0, -25.0), -2.0);
    const Pose off(Exp(Vec3(-0.02, 0.04, 0.1)) * T_G_O.R, T_G_O.p + Vec3(0.1, -0.2, -0.05));
    checkResidualJacobians(off * T_I_O.inverse(), T_I_O, m, anchor, "far from the anchor");
  }
  // Edge: level flat ground (m = 0), the IMU at the odometer, identity attitude.
  checkResidualJacobians(Pose(Mat3::Identity(), anchor.p_G_A), Pose(), Vec6::Zero(), anchor, "level, identity");
}

TEST_CASE("re-anchoring describes the same surface and its Jacobian is exact", "[manifold]") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  const ManifoldAnchor anchor = someAnchor();
  for (int trial = 0; trial < 5; ++trial) {
    Vec6 m;
    m << 0.05 * uni(rng), 0.05 * uni(rng), 0.05 * uni(rng), 0.2 * uni(rng), 0.2 * uni(rng), 0.5 * uni(rng);
    const Vec2 xy_new = anchor.p_G_A.head<2>() + Vec2(6.0 * uni(rng), 6.0 * uni(rng));
    const ManifoldReanchoring re = reanchorManifold(m, anchor, xy_new);

    // The new anchor sits on the surface at xy_new, so c' = 0.
    CHECK((re.anchor.p_G_A.head<2>() - xy_new).norm() < 1e-12);
    CHECK(re.anchor.p_G_A.z() == Approx(heightInG(m, anchor, xy_new)).margin(1e-12));
    CHECK(re.m(ManifoldParam::kC) == 0.0);
    CHECK((re.m.head<3>() - m.head<3>()).norm() == 0.0);  // curvature does not change
    // The same point set: equal heights everywhere, near and far.
    for (int k = 0; k < 20; ++k) {
      const Vec2 xy = xy_new + Vec2(30.0 * uni(rng), 30.0 * uni(rng));
      CHECK(heightInG(re.m, re.anchor, xy) == Approx(heightInG(m, anchor, xy)).margin(1e-10));
    }

    // The Jacobian against central differences of m -> m' at the fixed origin shift.
    const Vec3 delta = re.anchor.p_G_A - anchor.p_G_A;
    Mat6 J;
    const Vec6 m_shift = shiftManifoldOrigin(m, delta, &J);
    CHECK((m_shift - re.m).norm() < 1e-12);
    CHECK((J - re.d_new_d_old).norm() == 0.0);
    requireJacobianNear(J, numericalJacobian([&](const VecX& d) -> VecX {
                          return shiftManifoldOrigin(m + Vec6(d), delta) - m_shift;
                        }, 6), 1e-9, 1e-9, "d m' / d m");
    // The map is affine: a large step is mapped by J exactly, so J P J^T is
    // the exact covariance of m', not a linearization.
    const Vec6 big = (Vec6() << 0.3, -0.2, 0.5, 1.0, -2.0, 3.0).finished();
    CHECK((shiftManifoldOrigin(m + big, delta) - m_shift - J * big).norm() < 1e-12);
  }
}

TEST_CASE("maybeReanchor moves the anchor with the robot and keeps the filter's prediction", "[manifold]") {
  const Pose T_I_O = someImuToOdometer();
  ManifoldOptions options;
  options.reanchor_distance_m = 2.0;
  ManifoldUpdater updater(options);
  const Pose T_G_O0(Exp(Vec3(0.02, -0.03, 0.5)), Vec3(0.0, 0.0, 0.0));
  ManifoldPrior prior = updater.initialize(T_G_O0);
  CHECK((updater.anchor().p_G_A - T_G_O0.p).norm() == 0.0);
  // Slope from the attitude: the prior plane is normal to the robot's z axis.
  CHECK((manifoldGradient(prior.m, Vec2::Zero()).normalized() - T_G_O0.R.col(2)).norm() < 1e-12);
  prior.m.head<3>() << 0.03, -0.01, 0.02;  // a curved prior, so the shift mixes every parameter
  State state(manifoldStateInit(T_G_O0 * T_I_O.inverse(), prior));
  // Two clones measured, so m is correlated with the clones and the IMU.
  cloneAt(state, 100'000'000, Pose(Exp(Vec3(0.01, 0.02, 0.6)), Vec3(0.8, 0.3, 0.05)) * T_I_O.inverse(), 0.02, 0.05);
  REQUIRE(updater.update(state, 100'000'000, T_I_O).outcome == ManifoldUpdateOutcome::kApplied);
  cloneAt(state, 200'000'000, Pose(Exp(Vec3(-0.01, 0.0, 0.7)), Vec3(1.9, 0.5, 0.02)) * T_I_O.inverse(), 0.02, 0.05);
  REQUIRE(updater.update(state, 200'000'000, T_I_O).outcome == ManifoldUpdateOutcome::kApplied);
  const Clone& c = state.clone(200'000'000);

  // Not far enough (1.96 m): nothing changes.
  const Vec6 m_before = state.manifold();
  CHECK_FALSE(updater.maybeReanchor(state, Vec3(1.9, 0.5, 0.0)));
  CHECK((state.manifold() - m_before).norm() == 0.0);

  const ManifoldResidual res0 = manifoldResidual(c.T_G_I, T_I_O, state.manifold(), updater.anchor());
  const std::vector<StateBlock> blocks = {c.block(), state.manifoldBlock()};
  MatX H0(3, 12);
  H0 << res0.H_clone, res0.H_m;
  const MatX S0 = state.projectCovariance(H0, blocks);
  const MatX P_imu_m0 = state.covarianceOf({State::imuBlock(), state.manifoldBlock()});

  const Vec3 p_far(3.5, -1.0, 0.1);
  CHECK(updater.maybeReanchor(state, p_far));
  CHECK(updater.reanchorCount() == 1);
  CHECK((updater.anchor().p_G_A.head<2>() - p_far.head<2>()).norm() < 1e-12);
  CHECK(state.manifold()(ManifoldParam::kC) == 0.0);
  CHECK(healthyWithoutImu(state));

  // The same constraint in the new coordinates: residual, clone Jacobian and
  // predicted covariance H P H^T are unchanged; H_m' J = H_m.
  const ManifoldResidual res1 = manifoldResidual(c.T_G_I, T_I_O, state.manifold(), updater.anchor());
  CHECK((res1.r - res0.r).norm() < 1e-12);
  CHECK((res1.H_clone - res0.H_clone).norm() < 1e-12);
  const Vec3 delta = updater.anchor().p_G_A - prior.anchor.p_G_A;
  Mat6 J;
  shiftManifoldOrigin(m_before, delta, &J);
  CHECK((res1.H_m * J - res0.H_m).norm() < 1e-12);
  MatX H1(3, 12);
  H1 << res1.H_clone, res1.H_m;
  CHECK((state.projectCovariance(H1, blocks) - S0).norm() < 1e-12 * S0.norm());
  // The covariance of [IMU; m] is transformed by blockdiag(I, J).
  MatX T = MatX::Identity(21, 21);
  T.bottomRightCorner<6, 6>() = J;
  const MatX P_expected = T * P_imu_m0 * T.transpose();
  CHECK((state.covarianceOf({State::imuBlock(), state.manifoldBlock()}) - P_expected).norm() <
        1e-12 * P_expected.norm());
}

TEST_CASE("manifold updates pull noisy clones onto a tilted plane, a pose 1 m off is gated out", "[manifold]") {
  // Truth: the plane z = 0.3 + 0.1 x + 0.05 y in G, robots standing on it.
  const Vec6 plane_G = (Vec6() << 0.0, 0.0, 0.0, -0.1, -0.05, -0.3).finished();  // anchor at the origin of G
  const ManifoldAnchor origin;
  const Pose T_I_O(Exp(Vec3(0.0, 0.0, 0.2)), Vec3(0.2, 0.0, -0.3));
  const double sigma_rot = 0.03, sigma_pos = 0.1;
  const int kClones = 15;

  ManifoldOptions options;
  options.sigma_position_m = 0.01;
  options.sigma_normal_rad = 0.005;
  options.prior_slope_from_attitude = false;  // a level prior: the tilt must be learned
  options.prior_sigma_slope = 0.3;
  options.prior_sigma_curvature = 0.02;
  options.prior_sigma_offset_m = 0.3;
  options.reanchor_distance_m = 2.0;
  // This is about the update pulling clones onto the plane: no walk between them.
  options.sigma_rw_per_sqrt_s.setZero();
  ManifoldUpdater updater(options);

  std::mt19937 rng(2024);
  std::vector<Pose> truth, noisy;
  for (int k = 0; k < kClones; ++k) {
    const Vec2 xy(0.5 * k, 2.0 * std::sin(0.4 * k));
    truth.push_back(poseOnSurface(plane_G, origin, xy, 0.3 * k));
    noisy.push_back(boxplus(truth.back(), (Vec6() << normalVector(rng, sigma_rot), normalVector(rng, sigma_pos))
                                              .finished()));
  }
  // Noisy IMU poses (the odometer pose error is a transform of the IMU's).
  std::vector<Pose> noisy_imu;
  for (int k = 0; k < kClones; ++k) {
    const Pose T_G_I_true = truth[k] * T_I_O.inverse();
    noisy_imu.push_back(boxplus(T_G_I_true, boxminus(noisy[k] * T_I_O.inverse(), T_G_I_true)));
  }
  const ManifoldPrior prior = updater.initialize(noisy_imu[0] * T_I_O);
  State state(manifoldStateInit(noisy_imu[0], prior));

  std::vector<TimeNs> times;
  std::vector<double> var_z_before, var_tilt_before;
  double sq_z_before = 0.0, sq_tilt_before = 0.0;
  for (int k = 0; k < kClones; ++k) {
    const TimeNs t = (k + 1) * 100'000'000LL;
    cloneAt(state, t, noisy_imu[k], sigma_rot, sigma_pos);
    times.push_back(t);
    double vz, vt;
    odometerVariances(state, t, T_I_O, vz, vt);
    var_z_before.push_back(vz);
    var_tilt_before.push_back(vt);
    const Pose T_G_O = state.clone(t).T_G_I * T_I_O;
    sq_z_before += std::pow(T_G_O.p.z() - truth[k].p.z(), 2);
    sq_tilt_before += std::pow(tiltBetween(T_G_O, truth[k]), 2);
    const ManifoldUpdateStats stats = updater.update(state, t, T_I_O);
    CHECK(stats.outcome == ManifoldUpdateOutcome::kApplied);
    updater.maybeReanchor(state, T_G_O.p);
  }
  CHECK(updater.reanchorCount() >= 2);
  REQUIRE(healthyWithoutImu(state));

  double sq_z_after = 0.0, sq_tilt_after = 0.0;
  for (int k = 0; k < kClones; ++k) {
    const Pose T_G_O = state.clone(times[k]).T_G_I * T_I_O;
    const double e_z = T_G_O.p.z() - truth[k].p.z();
    sq_z_after += e_z * e_z;
    sq_tilt_after += std::pow(tiltBetween(T_G_O, truth[k]), 2);
    double vz, vt;
    odometerVariances(state, times[k], T_I_O, vz, vt);
    CHECK(vz < 0.25 * var_z_before[k]);
    CHECK(vt < 0.35 * var_tilt_before[k]);
    CHECK(std::abs(e_z) < 4.0 * std::sqrt(vz));  // and consistent
  }
  const double rms_z_before = std::sqrt(sq_z_before / kClones), rms_z_after = std::sqrt(sq_z_after / kClones);
  const double rms_tilt_before = std::sqrt(sq_tilt_before / kClones);
  const double rms_tilt_after = std::sqrt(sq_tilt_after / kClones);
  INFO("z RMS " << rms_z_before << " -> " << rms_z_after << " m, tilt RMS " << rms_tilt_before << " -> "
                << rms_tilt_after << " rad");
  CHECK(rms_z_after < 0.5 * rms_z_before);
  CHECK(rms_tilt_after < 0.5 * rms_tilt_before);
  // The estimated surface is the plane where the robot drove.
  for (int k = 0; k < kClones; ++k) {
    CHECK(heightInG(state.manifold(), updater.anchor(), truth[k].p.head<2>()) ==
          Approx(truth[k].p.z()).margin(0.05));
  }

  // Each clone once.
  const Vec6 m_used = state.manifold();
  CHECK(updater.update(state, times.back(), T_I_O).outcome == ManifoldUpdateOutcome::kAlreadyUsed);
  CHECK((state.manifold() - m_used).norm() == 0.0);

  // A new clone 1 m above the ground (a lifted wheel, a bad pose): gated out, nothing changes.
  const Pose next = poseOnSurface(plane_G, origin, Vec2(7.5, 1.0), 1.0);
  const Pose lifted(next.R, next.p + Vec3(0.0, 0.0, 1.0));
  const TimeNs t_bad = (kClones + 1) * 100'000'000LL;
  cloneAt(state, t_bad, lifted * T_I_O.inverse(), 0.01, 0.05);
  const Pose clone_before = state.clone(t_bad).T_G_I;
  const ManifoldUpdateStats bad = updater.update(state, t_bad, T_I_O);
  CHECK(bad.outcome == ManifoldUpdateOutcome::kGatedOut);
  CHECK(bad.residual(ManifoldRow::kPosition) == Approx(1.0).margin(0.1));
  CHECK(bad.mahalanobis_sq > 100.0);
  CHECK((state.manifold() - m_used).norm() == 0.0);
  CHECK(boxminus(state.clone(t_bad).T_G_I, clone_before).norm() == 0.0);
  // The same pose on the ground is accepted.
  const TimeNs t_good = t_bad + 100'000'000LL;
  cloneAt(state, t_good, next * T_I_O.inverse(), 0.01, 0.05);
  CHECK(updater.update(state, t_good, T_I_O).outcome == ManifoldUpdateOutcome::kApplied);
}

TEST_CASE("manifold updater: disabled, bad options, prior", "[manifold]") {
  ManifoldOptions off;
  off.enabled = false;
  ManifoldUpdater updater(off);
  const Pose T_I_O = someImuToOdometer();
  const ManifoldPrior prior = updater.initialize(Pose());
  State state(manifoldStateInit(Pose() * T_I_O.inverse(), prior));
  cloneAt(state, 1'000, Pose() * T_I_O.inverse(), 0.01, 0.05);
  const Vec6 m0 = state.manifold();
  CHECK(updater.update(state, 1'000, T_I_O).outcome == ManifoldUpdateOutcome::kDisabled);
  CHECK_FALSE(updater.maybeReanchor(state, Vec3(100.0, 0.0, 0.0)));
  CHECK((state.manifold() - m0).norm() == 0.0);

  // A state without the manifold: disabled even when the options enable it.
  ManifoldUpdater on{ManifoldOptions()};
  StateInit init = manifoldStateInit(Pose(), prior);
  init.use_manifold = false;
  State plain(init);
  plain.augmentClone();
  CHECK(on.update(plain, 0, T_I_O).outcome == ManifoldUpdateOutcome::kDisabled);

  // The level prior: mean zero (the plane z = z_anchor), the sigmas of the options.
  ManifoldOptions level;
  level.prior_slope_from_attitude = false;
  const ManifoldPrior p = manifoldPrior(Pose(Exp(Vec3(0.1, 0.0, 0.0)), Vec3(1.0, 2.0, 3.0)), level);
  CHECK(p.m.norm() == 0.0);
  CHECK((p.anchor.p_G_A - Vec3(1.0, 2.0, 3.0)).norm() == 0.0);
  CHECK(p.P_m(ManifoldParam::kA2, ManifoldParam::kA2) == Approx(level.prior_sigma_curvature * level.prior_sigma_curvature));
  CHECK(p.P_m(ManifoldParam::kB1, ManifoldParam::kB1) == Approx(level.prior_sigma_slope * level.prior_sigma_slope));
  CHECK(p.P_m(ManifoldParam::kC, ManifoldParam::kC) == Approx(level.prior_sigma_offset_m * level.prior_sigma_offset_m));
  // Upside down: no ground to stand on.
  CHECK_THROWS_AS(manifoldPrior(Pose(Exp(Vec3(M_PI, 0.0, 0.0)), Vec3::Zero()), ManifoldOptions()),
                  std::invalid_argument);

  ManifoldOptions bad;
  bad.sigma_position_m = 0.0;
  CHECK_THROWS_AS(ManifoldUpdater(bad), std::invalid_argument);
  bad = ManifoldOptions();
  bad.reanchor_distance_m = -1.0;
  CHECK_THROWS_AS(ManifoldUpdater(bad), std::invalid_argument);
}

TEST_CASE("manifold random walk per distance driven is added before each clone", "[manifold]") {
  ManifoldOptions options;
  options.sigma_rw_per_sqrt_m << 0.01, 0.02, 0.03, 0.04, 0.05, 0.06;
  options.sigma_rw_per_sqrt_s.setZero();  // only the per-distance walk
  ManifoldUpdater updater(options);
  const Pose T_I_O = someImuToOdometer();
  const ManifoldPrior prior = updater.initialize(Pose());
  State state(manifoldStateInit(T_I_O.inverse(), prior));
  cloneAt(state, 1'000, T_I_O.inverse(), 0.01, 0.02);
  REQUIRE(updater.update(state, 1'000, T_I_O).outcome == ManifoldUpdateOutcome::kApplied);
  // The next clone 3 m away horizontally (and 1 m up, so the gate rejects it
  // and only the random walk changes P_m).
  const Pose T_G_O(Mat3::Identity(), Vec3(1.8, -2.4, 1.0));
  cloneAt(state, 2'000, T_G_O * T_I_O.inverse(), 0.01, 0.02);
  const Vec6 var_before = state.covarianceOf({state.manifoldBlock()}).diagonal();
  REQUIRE(updater.update(state, 2'000, T_I_O).outcome == ManifoldUpdateOutcome::kGatedOut);
  const Vec6 added = state.covarianceOf({state.manifoldBlock()}).diagonal() - var_before;
  CHECK((added - options.sigma_rw_per_sqrt_m.cwiseAbs2() * 3.0).norm() < 1e-12);
  // A clone refused as already used adds nothing.
  CHECK(updater.update(state, 2'000, T_I_O).outcome == ManifoldUpdateOutcome::kAlreadyUsed);
  CHECK((state.covarianceOf({state.manifoldBlock()}).diagonal() - var_before - added).norm() == 0.0);

  ManifoldOptions bad;
  bad.sigma_rw_per_sqrt_m(2) = -1e-3;
  CHECK_THROWS_AS(ManifoldUpdater(bad), std::invalid_argument);
}

TEST_CASE("manifold release: a change of slope is absorbed, not locked out, a lifted pose still is rejected",
          "[manifold]") {
  // Level ground learned tightly at the anchor, then the robot drives onto a
  // 10 deg ramp: its clone, well known (tilt 2 mrad, 5 mm), is on the ramp
  // 0.05 m above the old plane with its z axis 0.17 rad off the old normal.
  const Pose T_I_O = someImuToOdometer();
  const Vec6 ramp = (Vec6() << 0.0, 0.0, 0.0, -std::tan(10.0 * M_PI / 180.0), 0.0, 0.0).finished();
  const auto run = [&](bool release, const Vec3& offset, ManifoldUpdateStats& stats, Vec6& var_m_added) {
    ManifoldOptions options;
    options.release_on_terrain_change = release;
    // m's covariance may grow by the release alone: no per-time walk.
    options.sigma_rw_per_sqrt_s.setZero();
    ManifoldUpdater updater(options);
    ManifoldPrior prior = updater.initialize(Pose());
    prior.P_m = Vec6(1e-4, 1e-4, 1e-4, 1e-6, 1e-6, 1e-6).asDiagonal();  // m known from many clones
    State state(manifoldStateInit(T_I_O.inverse(), prior));
    cloneAt(state, 1'000, T_I_O.inverse(), 0.002, 0.005);
    REQUIRE(updater.update(state, 1'000, T_I_O).outcome == ManifoldUpdateOutcome::kApplied);
    ManifoldAnchor at_ramp;
    at_ramp.p_G_A = Vec3(0.3, 0.0, 0.0);
    const Pose on_ramp = poseOnSurface(ramp, at_ramp, Vec2::Zero(), 0.2);
    const Pose T_G_O(on_ramp.R, on_ramp.p + offset);
    cloneAt(state, 2'000, T_G_O * T_I_O.inverse(), 0.002, 0.005);
    const Vec6 var_before = state.covarianceOf({state.manifoldBlock()}).diagonal();
    stats = updater.update(state, 2'000, T_I_O);
    var_m_added = state.covarianceOf({state.manifoldBlock()}).diagonal() - var_before;
    CHECK(updater.releaseCount() == (stats.released ? 1 : 0));
  };
  ManifoldUpdateStats stats;
  Vec6 added;
  // Without the release the gate rejects the ramp (and would keep rejecting: m never learns it).
  run(false, Vec3::Zero(), stats, added);
  CHECK(stats.outcome == ManifoldUpdateOutcome::kGatedOut);
  CHECK_FALSE(stats.released);
  CHECK(stats.mahalanobis_sq > 20.0);
  CHECK(added.norm() == 0.0);
  // With it: m is released by its prior variances and the clone applied, which tilts m towards the ramp.
  run(true, Vec3::Zero(), stats, added);
  CHECK(stats.outcome == ManifoldUpdateOutcome::kApplied);
  CHECK(stats.released);
  const ManifoldOptions defaults;
  CHECK(added(ManifoldParam::kB1) < defaults.prior_sigma_slope * defaults.prior_sigma_slope);  // released, then updated
  // A pose 1 m above the ramp is not a terrain change: the retry fails, nothing changes.
  run(true, Vec3(0.0, 0.0, 1.0), stats, added);
  CHECK(stats.outcome == ManifoldUpdateOutcome::kGatedOut);
  CHECK_FALSE(stats.released);
  CHECK(added.norm() == 0.0);
}

TEST_CASE("manifold adaptive walk: the per-time walk is added per clone, its a and b rows scaled down on a plane",
          "[manifold]") {
  // Clones exactly on level ground every 0.5 m and 0.5 s: the innovations are
  // zero, so after hold_m (10 m) the curvature and slope walk drops to min_scale
  // (c's walk does not). Then a clone 1 m up (gated, m not updated) shows the
  // walk added before it, and, as an exceedance, brings the full walk back.
  const Pose T_I_O = someImuToOdometer();
  const Vec6 sigma_t = (Vec6() << 1e-3, 2e-3, 3e-3, 4e-3, 5e-3, 6e-3).finished();
  const auto run = [&](bool adaptive, Vec6& added_before_lift, Vec6& added_after_lift) {
    ManifoldOptions options;
    options.sigma_rw_per_sqrt_s = sigma_t;
    options.adaptive_walk.enabled = adaptive;
    options.adaptive_walk.hold_m = 10.0;
    options.release_on_terrain_change = false;
    ManifoldUpdater updater(options);
    const ManifoldPrior prior = updater.initialize(Pose());
    State state(manifoldStateInit(T_I_O.inverse(), prior));
    constexpr TimeNs kStep = 500'000'000;
    int k = 0;
    for (; k <= 24; ++k) {  // 12 m
      const Pose T_G_O(Mat3::Identity(), Vec3(0.5 * k, 0.0, 0.0));
      cloneAt(state, (k + 1) * kStep, T_G_O * T_I_O.inverse(), 0.002, 0.005);
      const ManifoldUpdateStats stats = updater.update(state, (k + 1) * kStep, T_I_O);
      REQUIRE(stats.outcome == ManifoldUpdateOutcome::kApplied);
      CHECK(stats.walk_statistic < 1e-12);
      updater.maybeReanchor(state, T_G_O.p);
    }
    CHECK(updater.walkScale() == (adaptive ? options.adaptive_walk.min_scale : 1.0));
    for (Vec6* added : {&added_before_lift, &added_after_lift}) {
      const Pose lifted(Mat3::Identity(), Vec3(0.5 * k, 0.0, 1.0));
      cloneAt(state, (k + 1) * kStep, lifted * T_I_O.inverse(), 0.002, 0.005);
      const Vec6 var_before = state.covarianceOf({state.manifoldBlock()}).diagonal();
      const ManifoldUpdateStats stats = updater.update(state, (k + 1) * kStep, T_I_O);
      REQUIRE(stats.outcome == ManifoldUpdateOutcome::kGatedOut);
      *added = state.covarianceOf({state.manifoldBlock()}).diagonal() - var_before;
      ++k;
    }
    CHECK(updater.walkScale() == 1.0);  // the lifted clones are far above their covariance
  };
  Vec6 before, after;
  const Vec6 full = sigma_t.cwiseAbs2() * 0.5;  // sigma^2 dt, dt = 0.5 s
  run(false, before, after);
  CHECK((before - full).norm() < 1e-15);
  CHECK((after - full).norm() < 1e-15);
  run(true, before, after);
  const double s2 = 1e-6;  // min_scale^2 (default min_scale 1e-3)
  for (int i = 0; i < ManifoldParam::kC; ++i) CHECK(before(i) == Approx(s2 * full(i)).epsilon(1e-5));
  CHECK(before(ManifoldParam::kC) == Approx(full(ManifoldParam::kC)).epsilon(1e-9));
  CHECK((after - full).norm() < 1e-15);

  ManifoldOptions bad;
  bad.sigma_rw_per_sqrt_s(0) = -1e-3;
  CHECK_THROWS_AS(ManifoldUpdater(bad), std::invalid_argument);
  bad = ManifoldOptions();
  bad.adaptive_walk.min_scale = 0.0;
  CHECK_THROWS_AS(ManifoldUpdater(bad), std::invalid_argument);
}
