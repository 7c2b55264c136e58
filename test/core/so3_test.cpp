#include <catch2/catch.hpp>

#include <cmath>

#include "core/pose.h"
#include "core/so3.h"
#include "support/numerical_jacobian.h"

using namespace skidvio;
using skidvio::test::numericalJacobian;
using skidvio::test::requireJacobianNear;

namespace {
// Ordinary, tiny, zero, and near-pi rotations: where closed forms break.
std::vector<Vec3> testAngles() {
  return {Vec3(0.3, -0.2, 0.5),      Vec3(1e-9, -2e-9, 3e-9), Vec3::Zero(),          Vec3(1e-6, 0.0, 0.0),
          Vec3(0.0, 0.0, M_PI - 1e-7), Vec3(M_PI - 1e-4, 0.0, 0.0), Vec3(2.0, -1.5, 1.0).normalized() * 3.1,
          Vec3(1.0, 2.0, 3.0).normalized() * (M_PI - 1e-3)};
}
}  // namespace

TEST_CASE("skew is the cross product and unskew inverts it") {
  const Vec3 a(0.3, -1.2, 2.0), b(-0.7, 0.4, 1.1);
  CHECK((skew(a) * b - a.cross(b)).norm() < 1e-15);
  CHECK((unskew(skew(a)) - a).norm() < 1e-15);
  CHECK((skew(a) + skew(a).transpose()).norm() == 0.0);
}

TEST_CASE("Exp gives a rotation that matches Eigen's AngleAxis") {
  for (const Vec3& phi : testAngles()) {
    const Mat3 R = Exp(phi);
    CHECK((R * R.transpose() - Mat3::Identity()).norm() < 1e-12);
    CHECK(R.determinant() == Approx(1.0).epsilon(1e-12));
    const double angle = phi.norm();
    const Mat3 R_ref =
        angle > 0 ? Eigen::AngleAxisd(angle, phi / angle).toRotationMatrix() : Mat3::Identity().eval();
    CHECK((R - R_ref).norm() < 1e-12);
    CHECK((ExpQuat(phi).toRotationMatrix() - R).norm() < 1e-12);
  }
}

TEST_CASE("Log inverts Exp near zero and near pi") {
  for (const Vec3& phi : testAngles()) {
    INFO("phi = " << phi.transpose());
    const Vec3 back = Log(Exp(phi));
    // Relative accuracy holds at tiny angles too (the series, not 0/0).
    CHECK((back - phi).norm() <= 1e-9 * std::max(phi.norm(), 1e-300) + 1e-15);
    CHECK((Log(ExpQuat(phi)) - phi).norm() <= 1e-9 * std::max(phi.norm(), 1e-300) + 1e-15);
  }
  // Exactly pi: either sign of the axis is the same rotation.
  const Vec3 pi_axis(0.0, M_PI, 0.0);
  const Vec3 back = Log(Exp(pi_axis));
  CHECK(back.norm() == Approx(M_PI).epsilon(1e-12));
  CHECK((Exp(back) - Exp(pi_axis)).norm() < 1e-12);
}

TEST_CASE("Log angle is at most pi (shortest rotation)") {
  const Vec3 phi = Vec3(0.0, 0.0, 1.0) * (M_PI + 0.5);  // same as -(pi - 0.5) about z
  const Vec3 back = Log(Exp(phi));
  CHECK(back.norm() == Approx(M_PI - 0.5).epsilon(1e-12));
  CHECK(back.z() < 0.0);
}

TEST_CASE("right Jacobian matches numerical differentiation of Exp") {
  for (const Vec3& phi : testAngles()) {
    if (phi.norm() > M_PI - 1e-2) continue;  // Log of the perturbed rotation wraps at pi
    INFO("phi = " << phi.transpose());
    const Mat3 R0 = Exp(phi);
    // Exp(phi + d) = Exp(phi) Exp(Jr d)  =>  Log(R0^T Exp(phi + d)) = Jr d
    const MatX J_num = numericalJacobian(
        [&](const VecX& d) -> VecX { return Log(R0.transpose() * Exp(phi + d)); }, 3);
    requireJacobianNear(rightJacobian(phi), J_num, 1e-8, 1e-7, "Jr");
    requireJacobianNear(leftJacobian(phi), numericalJacobian(
        [&](const VecX& d) -> VecX { return Log(Exp(phi + d) * R0.transpose()); }, 3), 1e-8, 1e-7, "Jl");
  }
}

TEST_CASE("right Jacobian inverse is the inverse, and the derivative of Log") {
  for (const Vec3& phi : testAngles()) {
    INFO("phi = " << phi.transpose());
    CHECK((rightJacobianInverse(phi) * rightJacobian(phi) - Mat3::Identity()).norm() < 1e-9);
    if (phi.norm() > M_PI - 1e-2) continue;
    const Mat3 R0 = Exp(phi);
    // Log(R0 Exp(d)) = phi + Jr^-1 d
    const MatX J_num =
        numericalJacobian([&](const VecX& d) -> VecX { return Log(Mat3(R0 * Exp(d))) - phi; }, 3);
    requireJacobianNear(rightJacobianInverse(phi), J_num, 1e-8, 1e-7, "Jr^-1");
  }
}

TEST_CASE("orthonormalize returns the nearest rotation") {
  Mat3 R = Exp(Vec3(0.4, 0.1, -0.3));
  Mat3 noisy = R;
  noisy(0, 1) += 1e-4;
  const Mat3 fixed = orthonormalize(noisy);
  CHECK((fixed * fixed.transpose() - Mat3::Identity()).norm() < 1e-12);
  CHECK((fixed - R).norm() < 1e-4);
}

TEST_CASE("pose boxminus inverts boxplus, composition and inverse agree") {
  const Pose T(Exp(Vec3(0.2, -0.4, 1.3)), Vec3(1.0, -2.0, 0.5));
  Vec6 d;
  d << 0.01, -0.02, 0.03, 0.4, -0.5, 0.6;
  CHECK((boxminus(boxplus(T, d), T) - d).norm() < 1e-12);
  CHECK(boxminus(T, T).norm() < 1e-15);
  const Pose I = T * T.inverse();
  CHECK((I.R - Mat3::Identity()).norm() < 1e-12);
  CHECK(I.p.norm() < 1e-12);
  const Vec3 x(0.3, 0.2, -0.1);
  CHECK(((T.inverse() * (T * x)) - x).norm() < 1e-12);
  const Pose T2(Exp(Vec3(-0.3, 0.1, 0.2)), Vec3(0.1, 0.2, 0.3));
  CHECK(((T * T2) * x - T * (T2 * x)).norm() < 1e-12);
}
