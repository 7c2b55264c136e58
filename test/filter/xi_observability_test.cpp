#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>
#include <functional>
#include <random>

#include "filter/xi_observability.h"
#include "support/numerical_jacobian.h"

using namespace skidvio;

namespace {

Xi testXi() {
  Xi xi;
  xi << 0.03, 0.31, -0.27, 0.93, 0.88;
  return xi;
}

// Rank over 10 s of 10 Hz samples of a wheel-speed profile, w from the ICR model.
XiObservability rankOf(const std::function<Vec2(double)>& profile) {
  XiObservabilityWindow window(20.0, 10.0, XiObservabilityNoise{});
  const Xi xi = testXi();
  for (int i = 0; i < 100; ++i) {
    const double t = 0.1 * i;
    const Vec2 o = profile(t);
    window.add(fromSeconds(t), xi, o(0), o(1), icrVelocity(xi, o(0), o(1))(2));
  }
  return window.evaluate();
}

}  // namespace

TEST_CASE("xi is identifiable in general motion", "[observability]") {
  const XiObservability g = rankOf([](double t) { return Vec2(0.5 + 0.3 * std::sin(t), 0.6 + 0.4 * std::cos(0.7 * t)); });
  CHECK(g.rank == 5);
  CHECK_FALSE(g.degenerate);
  CHECK(g.excitation > 1e3);
}

TEST_CASE("the four degenerate motions of the paper's lemma are detected", "[observability]") {
  SECTION("(i) one wheel stays still") {
    CHECK(rankOf([](double t) { return Vec2(0.0, 0.5 + 0.3 * std::sin(t)); }).degenerate);
  }
  SECTION("(ii) no rotation: straight driving") {
    // alpha_l o_l = alpha_r o_r gives w = 0 while the speed varies.
    const Xi xi = testXi();
    const double k = xi(XiIndex::alpha_l) / xi(XiIndex::alpha_r);
    CHECK(rankOf([k](double t) {
            const double o_l = 0.5 + 0.3 * std::sin(t);
            return Vec2(o_l, k * o_l);
          }).degenerate);
  }
  SECTION("(iii) constant speeds: a constant-radius arc") {
    CHECK(rankOf([](double) { return Vec2(0.4, 0.8); }).degenerate);
  }
  SECTION("(iv) wheel speeds proportional: arcs of one radius at varying speed") {
    CHECK(rankOf([](double t) {
            const double o_l = 0.5 + 0.3 * std::sin(t);
            return Vec2(o_l, 1.7 * o_l);
          }).degenerate);
  }
}

TEST_CASE("the observability window forgets old motion", "[observability]") {
  XiObservabilityWindow window(2.0, 10.0, XiObservabilityNoise{});
  const Xi xi = testXi();
  for (int i = 0; i < 100; ++i) {  // 10 s of general motion ...
    const double t = 0.1 * i;
    const double o_l = 0.5 + 0.3 * std::sin(t), o_r = 0.6 + 0.4 * std::cos(0.7 * t);
    window.add(fromSeconds(t), xi, o_l, o_r, icrVelocity(xi, o_l, o_r)(2));
  }
  CHECK_FALSE(window.evaluate().degenerate);
  for (int i = 100; i < 200; ++i)  // ... then 10 s of a constant arc
    window.add(fromSeconds(0.1 * i), xi, 0.4, 0.8, icrVelocity(xi, 0.4, 0.8)(2));
  CHECK(window.evaluate().degenerate);
  CHECK(window.size() <= 21);
}

TEST_CASE("observability rows are the Jacobian of the paper's constraints", "[observability]") {
  // c_x = w y_C + v_x - w Y_l - beta_l dY o_l, c_y = -w x_C + v_y + w X_v,
  // c_w = w + beta_l o_l - beta_r o_r, in xi_bar = [Y_l, dY, X_v, beta_l, beta_r].
  const double o_l = 0.37, o_r = 0.81, w = 0.42;
  auto c = [&](const Vec5& e) {
    return Vec3(w * 0.1 + 0.5 - w * e(0) - e(3) * e(1) * o_l, -w * 0.2 + 0.05 + w * e(2), w + e(3) * o_l - e(4) * o_r);
  };
  const Xi xi = testXi();
  const double dY = xi(1) - xi(2);
  const Vec5 xi_bar(xi(1), dY, xi(0), xi(3) / dY, xi(4) / dY);
  Eigen::Matrix<double, 3, 5> num;
  for (int i = 0; i < 5; ++i) {
    Vec5 d = Vec5::Zero();
    d(i) = 1e-6;
    num.col(i) = (c(xi_bar + d) - c(xi_bar - d)) / 2e-6;
  }
  CHECK((xiObservabilityRows(xi, o_l, o_r, w) - num).norm() < 1e-8);
}

namespace {

// The sensors of config/sim_robot.yaml: track speeds 5e-3 m/s/sqrt(Hz) at
// 100 Hz (0.05 m/s a sample), gyro 1.2217e-4 rad/s/sqrt(Hz) read at the wheel
// samples (the estimator takes the newest 200 Hz IMU sample).
constexpr double kWheelDensity = 5e-3, kGyroDensity = 1.2217e-4;

struct Motion {
  double v;  ///< forward speed of O, m/s
  double w;  ///< yaw rate, rad/s
};

// The flag after 20 s at 100 Hz of a (v, w) profile, turned into true track
// speeds by the inverse ICR model and measured with the config's noise.
XiObservability noisyFlag(const std::function<Motion(double)>& profile, std::uint64_t seed = 7) {
  const Xi xi = testXi();
  XiObservabilityWindow window(10.0, 10.0, XiObservabilityNoise{kWheelDensity, kGyroDensity});
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n_o(0.0, kWheelDensity * std::sqrt(100.0)), n_w(0.0, kGyroDensity * std::sqrt(200.0));
  for (int i = 0; i < 2000; ++i) {
    const double t = 0.01 * i;
    const Motion m = profile(t);
    // v = (-Y_r a_l o_l + Y_l a_r o_r) / dY, w = (-a_l o_l + a_r o_r) / dY.
    const double o_l = (m.v - xi(XiIndex::Y_l) * m.w) / xi(XiIndex::alpha_l);
    const double o_r = (m.v - xi(XiIndex::Y_r) * m.w) / xi(XiIndex::alpha_r);
    window.add(fromSeconds(t), xi, o_l + n_o(rng), o_r + n_o(rng), m.w + n_w(rng));
  }
  return window.evaluate();
}

}  // namespace

TEST_CASE("degeneracy flag with the config's encoder and gyro noise", "[observability]") {
  constexpr double kPi = 3.14159265358979323846;
  SECTION("straight driving, speed varying, is degenerate") {
    const XiObservability o = noisyFlag([](double t) { return Motion{1.0 + 0.2 * std::sin(0.5 * t), 0.0}; });
    INFO("excitation " << o.excitation);
    CHECK(o.degenerate);
    CHECK(o.excitation < 3.0);  // noise only: ~1
  }
  SECTION("a constant-radius arc is degenerate") {
    const XiObservability o = noisyFlag([](double) { return Motion{0.8, 0.2}; });
    INFO("excitation " << o.excitation);
    CHECK(o.degenerate);
  }
  SECTION("spin in place, rate varying, is degenerate") {
    const XiObservability o = noisyFlag([](double t) { return Motion{0.0, 0.6 + 0.2 * std::sin(t)}; });
    INFO("excitation " << o.excitation);
    CHECK(o.degenerate);
  }
  SECTION("gentle general motion (paper-loop: yaw rate 0.006 .. 0.018 rad/s) is not degenerate") {
    // The old column-scaled singular value test flagged this: its smallest
    // relative singular value (~4e-3) is below what encoder noise alone gives
    // on a straight, so no rank tolerance separated the two.
    const XiObservability o =
        noisyFlag([kPi](double t) { return Motion{1.2, 0.012 + 0.006 * std::sin(2.0 * kPi * t / 20.0)}; });
    INFO("excitation " << o.excitation);
    CHECK_FALSE(o.degenerate);
    CHECK(o.excitation > 30.0);
  }
  SECTION("a straight turning into an arc is not degenerate") {
    const XiObservability o = noisyFlag([](double t) { return Motion{0.8, t < 12.0 ? 0.0 : 0.2}; });
    INFO("excitation " << o.excitation);
    CHECK_FALSE(o.degenerate);
  }
}

TEST_CASE("excitation is about 1 for noise alone, over seeds", "[observability]") {
  // A constant arc: every direction the motion does not excite carries only
  // noise, whose energy the noise Gram matrix predicts.
  double sum = 0.0;
  const int seeds = 10;
  for (int s = 0; s < seeds; ++s) sum += noisyFlag([](double) { return Motion{0.8, 0.2}; }, 100 + s).excitation;
  const double mean = sum / seeds;
  INFO("mean excitation " << mean);
  CHECK(mean > 0.2);
  CHECK(mean < 1.5);
}

TEST_CASE("denoised track speeds keep the mean speed and turn at the gyro's rate", "[observability]") {
  const Xi xi = testXi();
  for (const Vec3& in : {Vec3(0.7, 0.9, 0.31), Vec3(1.0, 1.0, 0.0), Vec3(-0.4, 0.4, -1.2), Vec3(0.0, 0.0, 0.5)}) {
    const Vec2 o = denoisedTrackSpeeds(xi, in(0), in(1), in(2));
    CHECK(o.sum() == Approx(in(0) + in(1)).margin(1e-12));
    CHECK(icrVelocity(xi, o(0), o(1))(2) == Approx(in(2)).margin(1e-12));
  }
}

TEST_CASE("the noise Gram matrix is E[N^T N] of D at the denoised speeds", "[observability]") {
  const Xi xi = testXi();
  const double s = 0.8, w = 0.3, var_s = 2.5e-4, var_w = 4e-6;
  auto D_of = [&](double s_, double w_) {
    const Vec2 o = denoisedTrackSpeeds(xi, s_, s_, w_);
    return xiObservabilityRows(xi, o(0), o(1), w_);
  };
  // Numerical derivatives of D (flattened) with respect to s and w.
  auto flat = [](const Mat3x5& M) { return Eigen::Map<const Eigen::Matrix<double, 15, 1>>(M.data()); };
  const MatX J = test::numericalJacobian(
      [&](const VecX& d) -> VecX { return flat(D_of(s + d(0), w + d(1))) - flat(D_of(s, w)); }, 2);
  Mat5 expected = Mat5::Zero();
  for (int k = 0; k < 2; ++k) {
    const Mat3x5 dD = Eigen::Map<const Mat3x5>(J.col(k).data());
    expected += (k == 0 ? var_s : var_w) * dD.transpose() * dD;
  }
  const Mat5 N = xiObservabilityNoiseGram(xi, var_s, var_w);
  CHECK((N - expected).norm() < 1e-9 * expected.norm());
  CHECK(Eigen::SelfAdjointEigenSolver<Mat5>(N).eigenvalues().minCoeff() > 0.0);
}

TEST_CASE("excitation does not depend on the parameterisation of xi", "[observability]") {
  // Generalized eigenvalues of (G, N) are invariant under G -> T^T G T,
  // N -> T^T N T: the reason for not scaling the columns.
  Mat5 G = Mat5::Zero(), N = Mat5::Zero();
  const Xi xi = testXi();
  for (int i = 0; i < 20; ++i) {
    const Mat3x5 D = xiObservabilityRows(xi, 0.5 + 0.1 * std::sin(i), 0.7, 0.2 + 0.05 * std::cos(0.5 * i));
    G += D.transpose() * D;
    N += xiObservabilityNoiseGram(xi, 1e-4, 1e-7);
  }
  Mat5 T;
  T << 2, 0, 0, 0, 1, 0, 100, 0, 0, 0, 0, 0, 0.01, 0, 0, 1, 0, 0, 3, 0, 0, 0, 1, 0, 5;
  const XiObservability a = xiObservabilityFromGram(G, N, 10.0);
  const XiObservability b = xiObservabilityFromGram(T.transpose() * G * T, T.transpose() * N * T, 10.0);
  for (int i = 0; i < 5; ++i) CHECK(b.excitations(i) == Approx(a.excitations(i)).epsilon(1e-6));
}
