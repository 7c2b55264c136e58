#include <catch2/catch.hpp>

#include <functional>

#include "filter/xi_observability.h"

using namespace skidvio;

namespace {

Xi testXi() {
  Xi xi;
  xi << 0.03, 0.31, -0.27, 0.93, 0.88;
  return xi;
}

// Rank over 10 s of 10 Hz samples of a wheel-speed profile, w from the ICR model.
XiObservability rankOf(const std::function<Vec2(double)>& profile) {
  XiObservabilityWindow window(20.0, 1e-6);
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
  CHECK(g.smallest_singular_value > 1e-3);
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
  XiObservabilityWindow window(2.0, 1e-6);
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
