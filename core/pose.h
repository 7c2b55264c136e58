#pragma once
/// Rigid transform T_A_B = (R_A_B, p_A_B): x_A = R_A_B x_B + p_A_B.
///
/// The tangent (error) vector of a pose is ordered [dtheta; dp] (6x1), with
/// the rotation perturbed on the right and the position additively
/// (DESIGN.md section 1):  (R, p) [+] [dtheta; dp] = (R Exp(dtheta), p + dp).
#include "core/so3.h"

namespace skidvio {

constexpr int kPoseRotOffset = 0;
constexpr int kPosePosOffset = 3;
constexpr int kPoseDim = 6;

struct Pose {
  Mat3 R = Mat3::Identity();
  Vec3 p = Vec3::Zero();

  Pose() = default;
  Pose(const Mat3& R_in, const Vec3& p_in) : R(R_in), p(p_in) {}
  Pose(const Quat& q, const Vec3& p_in) : R(q.normalized().toRotationMatrix()), p(p_in) {}

  static Pose Identity() { return Pose(); }

  /// T_A_B * T_B_C = T_A_C.
  Pose operator*(const Pose& T_B_C) const { return Pose(R * T_B_C.R, R * T_B_C.p + p); }
  /// T_A_B * x_B = x_A.
  Vec3 operator*(const Vec3& x_B) const { return R * x_B + p; }
  /// T_A_B.inverse() = T_B_A.
  Pose inverse() const { return Pose(R.transpose(), -(R.transpose() * p)); }

  Quat quat() const { return Quat(R); }
};

/// (R, p) [+] [dtheta; dp] = (R Exp(dtheta), p + dp).
Pose boxplus(const Pose& T, const Vec6& delta);

/// boxminus(boxplus(T, d), T) == d: [Log(T0.R^T T1.R); T1.p - T0.p].
Vec6 boxminus(const Pose& T1, const Pose& T0);

}  // namespace skidvio
