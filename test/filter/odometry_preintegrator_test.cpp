#include <catch2/catch.hpp>

#include <random>

#include "filter/odometry_preintegrator.h"
#include "filter/odometry_residual.h"
#include "support/numerical_jacobian.h"

using namespace skidvio;
using skidvio::test::numericalJacobian;
using skidvio::test::requireJacobianNear;

namespace {

Xi testXi() {
  Xi xi;
  xi << 0.04, 0.33, -0.29, 0.92, 0.87;
  return xi;
}

OdometryNoise testNoise() {
  OdometryNoise n;
  n.speed_density = 0.02;
  return n;
}

// 100 Hz wheel samples from a speed profile, starting at t = 0.
template <class Profile>
std::vector<WheelSample> makeSamples(Profile profile, double duration_s, double rate_hz = 100.0) {
  std::vector<WheelSample> samples;
  const int n = static_cast<int>(duration_s * rate_hz) + 1;
  for (int i = 0; i < n; ++i) {
    const double t = i / rate_hz;
    const Vec2 o = profile(t);
    samples.push_back({fromSeconds(t), o(0), o(1)});
  }
  return samples;
}

Vec6 poseDelta(const Pose& a, const Pose& b) { return boxminus(a, b); }

}  // namespace

TEST_CASE("arc matrix derivative matches numerical differentiation, across the series switch", "[odometry]") {
  for (double theta : {0.0, 1e-7, 9.9e-3, 1.01e-2, 0.3, -1.2, 2.5}) {
    INFO("theta = " << theta);
    Mat2 dV;
    arcMatrix(theta, &dV);
    const MatX num = numericalJacobian(
        [&](const VecX& d) -> VecX {
          const Mat2 V = arcMatrix(theta + d(0));
          return Eigen::Map<const Eigen::Vector4d>(V.data());
        },
        1, 1e-6);
    requireJacobianNear(Eigen::Map<const Eigen::Vector4d>(dV.data()), num, 1e-8, 1e-7, "dV/dtheta");
  }
  // The series (below) and the closed form (above) agree at the switch: a
  // first-order step across it lands on the other side to O(dtheta^2).
  Mat2 d_below, d_above;
  const Mat2 below = arcMatrix(0.99999e-2, &d_below), above = arcMatrix(1.00001e-2, &d_above);
  CHECK((below + d_below * 2e-7 - above).norm() < 1e-12);
  CHECK((d_below - d_above).norm() < 1e-6);
}

TEST_CASE("constant speeds integrate exactly: one step equals many, equals the circle", "[odometry]") {
  const Xi xi = testXi();
  const double o_l = 0.5, o_r = 0.9, T = 3.0;
  const PlanarVelocity v = icrVelocity(xi, o_l, o_r);
  OdometryPreintegrator one(xi, testNoise()), many(xi, testNoise());
  one.integrate(T, o_l, o_r);
  for (int i = 0; i < 300; ++i) many.integrate(T / 300, o_l, o_r);
  const OdometryIncrement a = one.result(), b = many.result();
  CHECK(poseDelta(a.T_Ob_Oe, b.T_Ob_Oe).norm() < 1e-12);
  // Closed form of a circular arc with side slip: yaw = w T, p = V(w T) [v_x, v_y] T.
  const double yaw = v(2) * T;
  const Vec2 p = arcMatrix(yaw) * v.head<2>() * T;
  CHECK(a.yaw_rad == Approx(yaw).epsilon(1e-12));
  CHECK((a.T_Ob_Oe.p.head<2>() - p).norm() < 1e-12);
  CHECK(a.T_Ob_Oe.p.z() == 0.0);
  CHECK(a.distance_m == Approx(v.head<2>().norm() * T));
  // Independent check: the arc's centre is the ICR, at distance |v| / |w| from every point of it.
  const Vec2 icr = Vec2(-v(1), v(0)) / v(2);
  CHECK((a.T_Ob_Oe.p.head<2>() - icr).norm() == Approx(icr.norm()).epsilon(1e-12));
}

TEST_CASE("straight driving and spin in place", "[odometry]") {
  Xi xi = testXi();
  xi(XiIndex::alpha_r) = xi(XiIndex::alpha_l);
  OdometryPreintegrator straight(xi, testNoise());
  straight.integrate(2.0, 1.0, 1.0);
  const OdometryIncrement s = straight.result();
  CHECK(s.yaw_rad == Approx(0.0).margin(1e-15));
  CHECK(s.T_Ob_Oe.p.x() == Approx(2.0 * xi(XiIndex::alpha_l)));
  CHECK(s.T_Ob_Oe.p.y() == Approx(0.0).margin(1e-15));

  // Spin in place about the ICR axis: the ordinary model turns about the origin.
  OdometryPreintegrator spin(differentialDriveXi(0.5), testNoise());
  spin.integrate(M_PI / 2.0, -0.25, 0.25);  // w = 0.5 / 0.5 = 1 rad/s for pi/2 s
  const OdometryIncrement r = spin.result();
  CHECK(r.yaw_rad == Approx(M_PI / 2.0));
  CHECK(r.T_Ob_Oe.p.norm() < 1e-12);
  CHECK(r.distance_m == Approx(0.0).margin(1e-15));
}

TEST_CASE("increment Jacobian w.r.t. xi matches numerical differentiation", "[odometry]") {
  struct Case {
    const char* name;
    std::function<Vec2(double)> profile;
  };
  const Case cases[] = {
      {"general varying motion", [](double t) { return Vec2(0.6 + 0.3 * std::sin(t), 0.8 - 0.4 * std::cos(1.3 * t)); }},
      {"straight driving", [](double) { return Vec2(1.0, 1.0); }},
      {"spin in place", [](double) { return Vec2(-0.5, 0.5); }},
      {"one wheel stopped", [](double) { return Vec2(0.0, 0.7); }},
      {"long turn past pi", [](double) { return Vec2(-0.2, 1.2); }},
  };
  const Xi xi = testXi();
  for (const Case& c : cases) {
    INFO(c.name);
    const auto samples = makeSamples(c.profile, 3.0);
    const TimeNs t0 = fromSeconds(0.123), t1 = fromSeconds(2.871);  // not on sample times
    const OdometryIncrement inc = preintegrateWheels(samples, t0, t1, xi, testNoise());
    const MatX num = numericalJacobian(
        [&](const VecX& d) -> VecX {
          const OdometryIncrement p = preintegrateWheels(samples, t0, t1, xi + d, testNoise());
          return poseDelta(p.T_Ob_Oe, inc.T_Ob_Oe);
        },
        5);
    requireJacobianNear(inc.d_pose_d_xi, num, 1e-7, 1e-6, "d_pose_d_xi");
  }
}

TEST_CASE("increment covariance matches Monte-Carlo wheel noise", "[odometry]") {
  const Xi xi = testXi();
  OdometryNoise noise = testNoise();
  noise.out_of_plane_floor_var = 0.0;
  const double dt = 0.01;
  const int steps = 50;
  auto o_l = [](int i) { return 0.6 + 0.004 * i; };
  auto o_r = [](int i) { return 0.9 - 0.003 * i; };
  OdometryPreintegrator nominal(xi, noise);
  for (int i = 0; i < steps; ++i) nominal.integrate(dt, o_l(i), o_r(i));
  const OdometryIncrement inc = nominal.result();

  std::mt19937_64 rng(42);
  // A held speed over dt with density sigma_c has std sigma_c / sqrt(dt).
  std::normal_distribution<double> n(0.0, noise.speed_density / std::sqrt(dt));
  const int runs = 4000;
  Eigen::Matrix<double, 6, Eigen::Dynamic> d(6, runs);
  for (int k = 0; k < runs; ++k) {
    OdometryPreintegrator noisy(xi, noise);
    for (int i = 0; i < steps; ++i) noisy.integrate(dt, o_l(i) + n(rng), o_r(i) + n(rng));
    d.col(k) = poseDelta(noisy.result().T_Ob_Oe, inc.T_Ob_Oe);
  }
  const Mat6 sample_cov = d * d.transpose() / runs;
  // The planar block (yaw, x, y); with 4000 runs a variance is within ~5% (1 sigma ~ 2.2%).
  for (int i : {kPoseRotOffset + 2, kPosePosOffset + 0, kPosePosOffset + 1}) {
    INFO("index " << i);
    CHECK(sample_cov(i, i) == Approx(inc.covariance(i, i)).epsilon(0.08));
  }
  // Correlation of x and yaw, whose sign and size the linearization must get right.
  const int yaw = kPoseRotOffset + 2, y = kPosePosOffset + 1;
  const double rho_mc = sample_cov(yaw, y) / std::sqrt(sample_cov(yaw, yaw) * sample_cov(y, y));
  const double rho = inc.covariance(yaw, y) / std::sqrt(inc.covariance(yaw, yaw) * inc.covariance(y, y));
  CHECK(rho_mc == Approx(rho).margin(0.05));
}

TEST_CASE("out-of-plane roughness noise grows with distance", "[odometry]") {
  OdometryNoise noise = testNoise();
  OdometryPreintegrator a(testXi(), noise), b(testXi(), noise);
  a.integrate(1.0, 1.0, 1.0);
  b.integrate(4.0, 1.0, 1.0);
  const OdometryIncrement ia = a.result(), ib = b.result();
  const int z = kPosePosOffset + 2, roll = kPoseRotOffset + 0;
  CHECK(ib.covariance(z, z) - noise.out_of_plane_floor_var ==
        Approx(4.0 * (ia.covariance(z, z) - noise.out_of_plane_floor_var)));
  CHECK(ia.covariance(roll, roll) ==
        Approx(noise.roll_pitch_per_sqrt_m * noise.roll_pitch_per_sqrt_m * ia.distance_m + noise.out_of_plane_floor_var));
  // Positive definite even standing still.
  OdometryPreintegrator still(testXi(), noise);
  still.integrate(1.0, 0.0, 0.0);
  CHECK(still.result().covariance.diagonal().minCoeff() > 0.0);
}

TEST_CASE("wheel preintegration interpolates at the ends and reports gaps", "[odometry]") {
  const Xi xi = testXi();
  // Constant speeds: the result must not depend on where the samples fall.
  const auto constant = makeSamples([](double) { return Vec2(0.4, 0.7); }, 2.0);
  OdometryPreintegrator direct(xi, testNoise());
  direct.integrate(1.5 - 0.237, 0.4, 0.7);
  const OdometryIncrement inc = preintegrateWheels(constant, fromSeconds(0.237), fromSeconds(1.5), xi, testNoise());
  CHECK(poseDelta(inc.T_Ob_Oe, direct.result().T_Ob_Oe).norm() < 1e-12);
  CHECK(inc.max_gap_s == Approx(0.01).epsilon(1e-6));

  // A linear speed ramp: trapezoidal steps are exact for the mean speed, so
  // the straight-line distance equals the integral of the speed.
  auto ramp = [](double t) { return Vec2(0.2 + 0.5 * t, 0.2 + 0.5 * t); };
  Xi sym = xi;
  sym(XiIndex::alpha_r) = sym(XiIndex::alpha_l);
  const auto ramp_samples = makeSamples(ramp, 2.0);
  const double t0 = 0.055, t1 = 1.945;
  const OdometryIncrement r = preintegrateWheels(ramp_samples, fromSeconds(t0), fromSeconds(t1), sym, testNoise());
  const double expected = sym(XiIndex::alpha_l) * (0.2 * (t1 - t0) + 0.25 * (t1 * t1 - t0 * t0));
  CHECK(r.T_Ob_Oe.p.x() == Approx(expected).epsilon(1e-12));

  // A 0.5 s hole in the samples shows up as the gap.
  std::vector<WheelSample> holed;
  for (const WheelSample& w : constant)
    if (w.t_ns < fromSeconds(0.6) || w.t_ns > fromSeconds(1.1)) holed.push_back(w);
  const OdometryIncrement h = preintegrateWheels(holed, fromSeconds(0.2), fromSeconds(1.4), xi, testNoise());
  CHECK(h.max_gap_s == Approx(0.52).margin(0.011));
  // Samples ending before t_end: the uncovered tail is the gap.
  const OdometryIncrement tail = preintegrateWheels(constant, fromSeconds(1.5), fromSeconds(2.7), xi, testNoise());
  CHECK(tail.max_gap_s == Approx(0.7).margin(1e-9));
}

TEST_CASE("odometry residual is zero for consistent clones and its Jacobians match", "[odometry]") {
  const Xi xi = testXi();
  const auto samples = makeSamples([](double t) { return Vec2(0.5 + 0.2 * t, 0.9 - 0.1 * t); }, 3.0);
  const OdometryIncrement inc = preintegrateWheels(samples, 0, fromSeconds(2.5), xi, testNoise());
  const Pose T_I_O(Exp(Vec3(0.02, -0.03, 1.4)), Vec3(-0.15, 0.05, -0.2));
  const Pose T_G_I0(Exp(Vec3(0.1, -0.05, 2.0)), Vec3(3.0, -1.0, 0.4));
  // Clone 1 exactly where the increment says.
  const Pose T_G_I1 = T_G_I0 * T_I_O * inc.T_Ob_Oe * T_I_O.inverse();
  CHECK(odometryResidual(T_G_I0, T_G_I1, T_I_O, inc, xi).r.norm() < 1e-12);

  // Jacobians away from the solution, and with xi moved off xi_lin.
  Vec6 off;
  off << 0.05, -0.04, 0.1, 0.3, -0.2, 0.1;
  const Pose T_G_I1_off = boxplus(T_G_I1, off);
  Xi xi_off = xi;
  xi_off << 0.06, 0.30, -0.31, 0.95, 0.85;
  const OdometryResidual res = odometryResidual(T_G_I0, T_G_I1_off, T_I_O, inc, xi_off);
  auto r_at = [&](const Pose& a, const Pose& b, const Xi& x) -> VecX {
    return odometryResidual(a, b, T_I_O, inc, x, false).r - res.r;
  };
  requireJacobianNear(res.H_clone0,
                      numericalJacobian([&](const VecX& d) { return r_at(boxplus(T_G_I0, d), T_G_I1_off, xi_off); }, 6),
                      1e-7, 1e-6, "H_clone0");
  requireJacobianNear(res.H_clone1,
                      numericalJacobian([&](const VecX& d) { return r_at(T_G_I0, boxplus(T_G_I1_off, d), xi_off); }, 6),
                      1e-7, 1e-6, "H_clone1");
  requireJacobianNear(res.H_xi,
                      numericalJacobian([&](const VecX& d) { return r_at(T_G_I0, T_G_I1_off, xi_off + d); }, 5), 1e-7,
                      1e-6, "H_xi");
}

TEST_CASE("yaw-matching speed offset turns the increment by the target yaw", "[odometry]") {
  const auto samples = makeSamples([](double t) { return Vec2(0.8 + 0.1 * t, 1.0 - 0.05 * t); }, 1.0);
  const OdometryIncrement inc = preintegrateWheels(samples, fromSeconds(0.1), fromSeconds(0.7), testXi(), testNoise());
  for (double target : {inc.yaw_rad, 0.0, -0.05, 0.3}) {
    INFO("target yaw " << target);
    const Vec2 offset = yawMatchingSpeedOffset(inc, target);
    CHECK(offset(0) == Approx(-offset(1)));
    auto shifted = samples;
    for (WheelSample& w : shifted) {
      w.v_left += offset(0);
      w.v_right += offset(1);
    }
    const OdometryIncrement moved =
        preintegrateWheels(shifted, fromSeconds(0.1), fromSeconds(0.7), testXi(), testNoise());
    CHECK(moved.yaw_rad == Approx(target).margin(1e-12));
  }
}

TEST_CASE("denoised xi Jacobian: constant speeds at the target yaw, blind to the sample noise", "[odometry]") {
  const Xi xi = testXi();
  const double o_l = 0.9, o_r = 1.1, T = 0.4;
  const auto clean = makeSamples([&](double) { return Vec2(o_l, o_r); }, 1.0);
  const OdometryIncrement clean_inc = preintegrateWheels(clean, fromSeconds(0.2), fromSeconds(0.2 + T), xi, testNoise());

  // At constant speeds and the wheels' own yaw it is the increment's Jacobian.
  requireJacobianNear(denoisedXiJacobian(clean, clean_inc, clean_inc.yaw_rad), clean_inc.d_pose_d_xi, 1e-12, 1e-10,
                      "constant speeds");

  // Noisy samples with the clean increment's yaw as target: the clean Jacobian
  // up to the common-mode noise of the mean (the noisy one is far off).
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.05);
  auto noisy = clean;
  for (WheelSample& w : noisy) {
    w.v_left += noise(rng);
    w.v_right += noise(rng);
  }
  const OdometryIncrement noisy_inc = preintegrateWheels(noisy, fromSeconds(0.2), fromSeconds(0.2 + T), xi, testNoise());
  const Mat65 denoised = denoisedXiJacobian(noisy, noisy_inc, clean_inc.yaw_rad);
  const Mat65 error_denoised = denoised - clean_inc.d_pose_d_xi;
  const Mat65 error_noisy = noisy_inc.d_pose_d_xi - clean_inc.d_pose_d_xi;
  INFO("denoised - clean\n" << error_denoised << "\nnoisy - clean\n" << error_noisy);
  // What the differential noise drives (yaw row: X_v, Y_l, Y_r; lateral row:
  // X_v, Y_l, Y_r) is clean; the alpha columns keep the common-mode noise of
  // the mean speeds (relative 1e-2 here; its bias on the update is what
  // common_mode_speed_bias.h compensates).
  const int yaw_row = kPoseRotOffset + 2, lateral_row = kPosePosOffset + 1;
  CHECK(error_denoised.block<1, 3>(yaw_row, 0).norm() < 1e-12);
  CHECK(error_denoised.block<1, 3>(lateral_row, 0).norm() < 0.1 * error_noisy.block<1, 3>(lateral_row, 0).norm());
  // The yaw row is exactly the clean one in the dY direction: turning by the
  // same yaw, d yaw / d Y_l = yaw / dY for both.
  const double dY = xi(XiIndex::Y_l) - xi(XiIndex::Y_r);
  CHECK(denoised(kPoseRotOffset + 2, XiIndex::Y_l) == Approx(-clean_inc.yaw_rad / dY).epsilon(1e-9));

  // Empty interval: the increment's own Jacobian.
  const OdometryIncrement empty = preintegrateWheels(clean, fromSeconds(0.3), fromSeconds(0.3), xi, testNoise());
  CHECK(denoisedXiJacobian(clean, empty, 0.1) == empty.d_pose_d_xi);
}
