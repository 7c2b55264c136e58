#include <catch2/catch.hpp>

#include "core/icr_model.h"
#include "support/numerical_jacobian.h"

using namespace skidvio;
using skidvio::test::numericalJacobian;
using skidvio::test::requireJacobianNear;

namespace {
Xi jackalLikeXi() {
  Xi xi;
  xi << 0.03, 0.31, -0.27, 0.93, 0.88;  // deliberately asymmetric
  return xi;
}
}  // namespace

TEST_CASE("ICR model reduces to differential drive for xi = [0, b/2, -b/2, 1, 1]") {
  const double b = 0.5;
  const Xi xi = differentialDriveXi(b);
  const double o_l = 0.7, o_r = 1.1;
  const PlanarVelocity v = icrVelocity(xi, o_l, o_r);
  CHECK(v(0) == Approx(0.5 * (o_l + o_r)));
  CHECK(v(1) == Approx(0.0).margin(1e-15));
  CHECK(v(2) == Approx((o_r - o_l) / b));
}

TEST_CASE("ICR model reproduces the ICR definitions of paper eq. ICR") {
  const Xi xi = jackalLikeXi();
  const double o_l = 0.4, o_r = 0.9;
  const PlanarVelocity v = icrVelocity(xi, o_l, o_r);
  const double w = v(2);
  // Y_l = -(alpha_l o_l - v_x) / w, Y_r likewise, X_v = -v_y / w.
  CHECK(-(xi(XiIndex::alpha_l) * o_l - v(0)) / w == Approx(xi(XiIndex::Y_l)));
  CHECK(-(xi(XiIndex::alpha_r) * o_r - v(0)) / w == Approx(xi(XiIndex::Y_r)));
  CHECK(-v(1) / w == Approx(xi(XiIndex::X_v)));
  // Equal wheel speeds with equal alpha: straight, no yaw, no side slip.
  Xi sym = xi;
  sym(XiIndex::alpha_r) = sym(XiIndex::alpha_l);
  const PlanarVelocity straight = icrVelocity(sym, 1.0, 1.0);
  CHECK(straight(0) == Approx(sym(XiIndex::alpha_l)));
  CHECK(straight(1) == Approx(0.0).margin(1e-15));
  CHECK(straight(2) == Approx(0.0).margin(1e-15));
}

TEST_CASE("ICR model Jacobians match numerical differentiation") {
  struct Case {
    const char* name;
    double o_l, o_r;
  };
  const Case cases[] = {{"general arc", 0.4, 0.9},
                        {"straight driving", 1.2, 1.2},
                        {"spin in place", -0.6, 0.6},
                        {"one wheel stopped", 0.0, 0.8},
                        {"standing still", 0.0, 0.0},
                        {"reverse", -0.9, -0.5}};
  const Xi xi = jackalLikeXi();
  for (const Case& c : cases) {
    INFO(c.name);
    Mat35 J_xi;
    Mat32 J_o;
    icrVelocity(xi, c.o_l, c.o_r, &J_xi, &J_o);
    const MatX num_xi = numericalJacobian(
        [&](const VecX& d) -> VecX { return icrVelocity(xi + d, c.o_l, c.o_r) - icrVelocity(xi, c.o_l, c.o_r); },
        5);
    const MatX num_o = numericalJacobian(
        [&](const VecX& d) -> VecX {
          return icrVelocity(xi, c.o_l + d(0), c.o_r + d(1)) - icrVelocity(xi, c.o_l, c.o_r);
        },
        2);
    requireJacobianNear(J_xi, num_xi, 1e-8, 1e-7, "d_vel_d_xi");
    requireJacobianNear(J_o, num_o, 1e-8, 1e-7, "d_vel_d_o");
  }
}

TEST_CASE("xi validation names the problem") {
  CHECK(xiProblem(jackalLikeXi()).empty());
  CHECK_NOTHROW(validateXi(jackalLikeXi()));

  Xi narrow = jackalLikeXi();
  narrow(XiIndex::Y_l) = 0.01;
  narrow(XiIndex::Y_r) = -0.01;
  CHECK_THROWS_WITH(validateXi(narrow), Catch::Contains("Y_l - Y_r"));

  Xi swapped = jackalLikeXi();
  std::swap(swapped(XiIndex::Y_l), swapped(XiIndex::Y_r));
  CHECK_THROWS_WITH(validateXi(swapped), Catch::Contains("Y_l - Y_r"));

  Xi bad_alpha = jackalLikeXi();
  bad_alpha(XiIndex::alpha_r) = 0.0;
  CHECK_THROWS_WITH(validateXi(bad_alpha), Catch::Contains("alpha"));

  Xi nan_xi = jackalLikeXi();
  nan_xi(0) = std::nan("");
  CHECK_THROWS_WITH(validateXi(nan_xi), Catch::Contains("not finite"));
}
