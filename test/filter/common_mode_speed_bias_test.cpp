#include <catch2/catch.hpp>

#include <random>

#include "filter/common_mode_speed_bias.h"
#include "filter/odometry_residual.h"

using namespace skidvio;

namespace {

// A gentle left turn at constant speeds, 100 Hz wheel samples, the
// simulator's wheel noise (0.05 m/s per sample), one 0.2 s interval: what the
// wheel-inertial filter sees on a long straight of paper-loop.
struct Interval {
  Xi xi = (Xi() << 0.01, 0.29, -0.31, 0.95, 0.93).finished();
  Vec2 o_true = Vec2(1.22, 1.28);
  double rate_hz = 100.0;
  double sigma_sample = 0.05;
  TimeNs t0 = fromSeconds(0.1), t1 = fromSeconds(0.3);
  OdometryNoise noise() const {
    OdometryNoise n;
    n.speed_density = sigma_sample / std::sqrt(rate_hz);
    return n;
  }
  std::vector<WheelSample> samples(const std::vector<Vec2>& n) const {
    std::vector<WheelSample> out;
    for (std::size_t i = 0; i < n.size(); ++i) {
      const Vec2 o = o_true + n[i];
      out.push_back({fromSeconds(i / rate_hz), o(0), o(1)});
    }
    return out;
  }
};

}  // namespace

TEST_CASE("common-mode speed noise: derivatives of the residual and its xi Jacobian", "[odometry]") {
  const Interval iv;
  const auto clean = iv.samples(std::vector<Vec2>(60, Vec2::Zero()));
  const OdometryIncrement inc = preintegrateWheels(clean, iv.t0, iv.t1, iv.xi, iv.noise());
  const CommonModeSpeedNoise cm = commonModeSpeedNoise(inc, iv.o_true, iv.noise().speed_density);
  // Driving both tracks faster by c moves the increment forward by about
  // alpha_mean c T (the residual the other way), and d dp_x / d alpha_l by T/2-ish.
  const double T = 0.2, alpha_mean = 0.5 * (iv.xi(3) + iv.xi(4));
  const double dY = iv.xi(1) - iv.xi(2);
  CHECK(cm.d_r_d_c(kPosePosOffset) == Approx(-alpha_mean * T).epsilon(0.02));
  // v_x = (-Y_r alpha_l o_l + Y_l alpha_r o_r) / dY: d^2 x / d alpha_l dc = -Y_r / dY T.
  CHECK(cm.d_H_xi_d_c(kPosePosOffset, XiIndex::alpha_l) == Approx(iv.xi(2) / dY * T).epsilon(0.02));
  CHECK(cm.variance == Approx(iv.noise().speed_density * iv.noise().speed_density / (2 * T)));
  // An empty interval has nothing to compensate.
  OdometryIncrement empty = inc;
  empty.t_end_ns = empty.t_begin_ns;
  CHECK(commonModeSpeedNoise(empty, iv.o_true, 0.005).variance == 0.0);
}

TEST_CASE("common-mode speed noise: the correction cancels the update's Monte-Carlo bias on xi", "[odometry]") {
  // The update of xi alone, dx = -P H_xi^T S^-1 r, with P and S fixed, over
  // noisy draws of the wheel samples; the clones are the true motion. Draws
  // come in antithetic pairs (n, -n), so the part of dx linear in the noise
  // cancels exactly and the mean is the second-order bias the correction
  // models, plus the residual's own curvature in the noise (not modelled).
  const Interval iv;
  const auto clean = iv.samples(std::vector<Vec2>(60, Vec2::Zero()));
  const OdometryIncrement clean_inc = preintegrateWheels(clean, iv.t0, iv.t1, iv.xi, iv.noise());
  const Pose T_G_I0 = Pose::Identity();
  const Pose T_G_I1 = clean_inc.T_Ob_Oe;
  const Pose T_I_O = Pose::Identity();

  Mat5 P = Vec5(0.05, 0.1, 0.1, 0.02, 0.02).cwiseAbs2().asDiagonal();
  // S at the noise-free point: H_xi P H_xi^T + R of the clean increment.
  const OdometryResidual clean_res = odometryResidual(T_G_I0, T_G_I1, T_I_O, clean_inc, iv.xi);
  const Mat6 S = clean_res.H_xi * P * clean_res.H_xi.transpose() + clean_inc.covariance;
  const Mat6 S_inv = S.inverse();

  std::mt19937 rng(7);
  std::normal_distribution<double> normal(0.0, iv.sigma_sample);
  Vec5 mean_dx = Vec5::Zero(), mean_dx_oracle = Vec5::Zero(), mean_correction = Vec5::Zero();
  const int pairs = 4000;
  for (int k = 0; k < pairs; ++k) {
    std::vector<Vec2> n(60);
    for (Vec2& v : n) v = Vec2(normal(rng), normal(rng));
    for (double sign : {1.0, -1.0}) {
      std::vector<Vec2> ns = n;
      for (Vec2& v : ns) v *= sign;
      const auto samples = iv.samples(ns);
      OdometryIncrement inc = preintegrateWheels(samples, iv.t0, iv.t1, iv.xi, iv.noise());
      const double clone_yaw = clean_inc.yaw_rad;
      inc.d_pose_d_xi = denoisedXiJacobian(samples, inc, clone_yaw);
      const OdometryResidual res = odometryResidual(T_G_I0, T_G_I1, T_I_O, inc, iv.xi);
      mean_dx += -P * res.H_xi.transpose() * S_inv * res.r / (2.0 * pairs);
      // The same update with the noise-free Jacobian (an oracle): what the
      // residual's own curvature in the noise gives, not the Jacobian's noise.
      mean_dx_oracle += -P * clean_res.H_xi.transpose() * S_inv * res.r / (2.0 * pairs);
      const CommonModeSpeedNoise cm = commonModeSpeedNoise(inc, denoisedSpeeds(samples, inc, clone_yaw),
                                                           iv.noise().speed_density);
      mean_correction += commonModeBiasCorrection(P, S, cm) / (2.0 * pairs);
    }
  }
  INFO("mean dx " << mean_dx.transpose() << "\noracle " << mean_dx_oracle.transpose() << "\nmodel correction "
                   << mean_correction.transpose());
  const Vec5 jacobian_bias = mean_dx - mean_dx_oracle;
  // The bias pushes both track scales down, and the model accounts for it.
  CHECK(mean_dx(XiIndex::alpha_l) < 0.0);
  CHECK(mean_dx(XiIndex::alpha_r) < 0.0);
  for (int i : {XiIndex::alpha_l, XiIndex::alpha_r}) {
    CHECK(mean_correction(i) == Approx(-jacobian_bias(i)).epsilon(0.15));
    // What is left is the residual's curvature (about a sixth, the other way).
    CHECK(std::abs(mean_dx(i) + mean_correction(i)) < 0.35 * std::abs(mean_dx(i)));
  }
  // The yaw matching keeps the differential noise out of the Jacobian: the
  // correction does not touch the ICR positions.
  for (int i : {XiIndex::X_v, XiIndex::Y_l, XiIndex::Y_r})
    CHECK(std::abs(mean_correction(i)) < 0.01 * std::abs(mean_correction(XiIndex::alpha_l)));
}
