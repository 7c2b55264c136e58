#include "core/so3.h"

#include <Eigen/SVD>
#include <cmath>

namespace skidvio {
namespace {
// Below this angle the closed forms are replaced by their Taylor series: the
// series error is O(theta^4) ~ 1e-20, far below double precision.
constexpr double kSmallAngle = 1e-5;
}  // namespace

Mat3 skew(const Vec3& v) {
  Mat3 S;
  S << 0.0, -v.z(), v.y(),
       v.z(), 0.0, -v.x(),
       -v.y(), v.x(), 0.0;
  return S;
}

Vec3 unskew(const Mat3& S) { return Vec3(S(2, 1) - S(1, 2), S(0, 2) - S(2, 0), S(1, 0) - S(0, 1)) * 0.5; }

Mat3 Exp(const Vec3& phi) {
  const double theta2 = phi.squaredNorm();
  const double theta = std::sqrt(theta2);
  const Mat3 K = skew(phi);
  if (theta < kSmallAngle) {
    return Mat3::Identity() + K + 0.5 * K * K;
  }
  return Mat3::Identity() + (std::sin(theta) / theta) * K + ((1.0 - std::cos(theta)) / theta2) * K * K;
}

Quat ExpQuat(const Vec3& phi) {
  const double theta = phi.norm();
  const double half = 0.5 * theta;
  // sin(half)/theta -> 1/2 - theta^2/48 near zero.
  const double k = theta < kSmallAngle ? 0.5 - theta * theta / 48.0 : std::sin(half) / theta;
  return Quat(std::cos(half), k * phi.x(), k * phi.y(), k * phi.z());
}

Vec3 Log(const Quat& q_in) {
  Quat q = q_in.normalized();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // shortest rotation, angle <= pi
  const Vec3 v = q.vec();
  const double s = v.norm();
  if (s < kSmallAngle) {
    // angle = 2 atan(s/w) ~ 2 s / w (1 - s^2 / (3 w^2))
    return (2.0 / q.w()) * (1.0 - s * s / (3.0 * q.w() * q.w())) * v;
  }
  const double angle = 2.0 * std::atan2(s, q.w());
  return (angle / s) * v;
}

// Eigen's matrix-to-quaternion conversion (Shepperd's method) is stable for
// any near-orthonormal R; the quaternion is renormalized in Log(Quat).
Vec3 Log(const Mat3& R) { return Log(Quat(R)); }

Mat3 rightJacobian(const Vec3& phi) {
  const double theta2 = phi.squaredNorm();
  const double theta = std::sqrt(theta2);
  const Mat3 K = skew(phi);
  if (theta < kSmallAngle) {
    return Mat3::Identity() - 0.5 * K + (1.0 / 6.0) * K * K;
  }
  return Mat3::Identity() - ((1.0 - std::cos(theta)) / theta2) * K +
         ((theta - std::sin(theta)) / (theta2 * theta)) * K * K;
}

Mat3 rightJacobianInverse(const Vec3& phi) {
  const double theta2 = phi.squaredNorm();
  const double theta = std::sqrt(theta2);
  const Mat3 K = skew(phi);
  if (theta < kSmallAngle) {
    return Mat3::Identity() + 0.5 * K + (1.0 / 12.0) * K * K;
  }
  // 1/theta^2 - cot(theta/2) / (2 theta): finite on (0, 2 pi), zero-free at pi.
  const double half = 0.5 * theta;
  const double c = 1.0 / theta2 - std::cos(half) / (2.0 * theta * std::sin(half));
  return Mat3::Identity() + 0.5 * K + c * K * K;
}

Mat3 leftJacobian(const Vec3& phi) { return rightJacobian(-phi); }

Mat3 orthonormalize(const Mat3& R) {
  Eigen::JacobiSVD<Mat3> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 U = svd.matrixU();
  const Mat3 V = svd.matrixV();
  if ((U * V.transpose()).determinant() < 0.0) U.col(2) = -U.col(2);
  return U * V.transpose();
}

}  // namespace skidvio
