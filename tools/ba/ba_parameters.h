#pragma once
/// The parameter blocks of the sliding-window BA (docs/ba.md "Variables"):
/// how a keyframe's variables are laid out in the double arrays Ceres moves.
///
///   pose        [q_x, q_y, q_z, q_w, p_x, p_y, p_z]   T_G_I (Hamilton, as Eigen's coeffs())
///   speed_bias  [v_G_I (3), b_g (3), b_a (3)]
///   xi          [X_v, Y_l, Y_r, alpha_l, alpha_r]      (core/icr_model.h)
///   m           [a1 a2 a3 b1 b2 c]                     (filter/manifold_surface.h), about the keyframe's anchor
///   rho         inverse depth of a landmark in its host camera, 1/m
///
/// Tangent of a pose: [dtheta (3); dp (3)], R = R_hat Exp(dtheta), p = p_hat
/// + dp, exactly core/pose.h's boxplus (tools/ba/pose_manifold.h).
#include "core/pose.h"
#include "filter/imu_state.h"

namespace skidvio::ba {

constexpr int kPoseParamSize = 7;
constexpr int kPoseQuatOffset = 0;
constexpr int kPosePositionOffset = 4;
constexpr int kPoseTangentSize = 6;

/// Offsets in the speed_bias block.
struct SpeedBias {
  static constexpr int kVel = 0;  ///< v_G_I, m/s
  static constexpr int kBg = 3;   ///< b_g, rad/s
  static constexpr int kBa = 6;   ///< b_a, m/s^2
  static constexpr int kSize = 9;
};

constexpr int kXiSize = 5;
constexpr int kManifoldSize = 6;

/// T_G_I of a pose block.
inline Pose poseFromParams(const double* x) {
  const Eigen::Map<const Eigen::Quaterniond> q(x + kPoseQuatOffset);
  return Pose(q.normalized().toRotationMatrix(), Eigen::Map<const Vec3>(x + kPosePositionOffset));
}

inline void poseToParams(const Pose& T, double* x) {
  Eigen::Map<Eigen::Quaterniond>(x + kPoseQuatOffset) = Quat(T.R).normalized();
  Eigen::Map<Vec3>(x + kPosePositionOffset) = T.p;
}

/// The IMU state of a keyframe from its pose and speed_bias blocks.
inline ImuState imuStateFromParams(const double* pose, const double* speed_bias) {
  const Pose T = poseFromParams(pose);
  ImuState x;
  x.R_G_I = T.R;
  x.p_G_I = T.p;
  x.v_G_I = Eigen::Map<const Vec3>(speed_bias + SpeedBias::kVel);
  x.b_g = Eigen::Map<const Vec3>(speed_bias + SpeedBias::kBg);
  x.b_a = Eigen::Map<const Vec3>(speed_bias + SpeedBias::kBa);
  return x;
}

inline void imuStateToParams(const ImuState& x, double* pose, double* speed_bias) {
  poseToParams(x.pose(), pose);
  Eigen::Map<Vec3>(speed_bias + SpeedBias::kVel) = x.v_G_I;
  Eigen::Map<Vec3>(speed_bias + SpeedBias::kBg) = x.b_g;
  Eigen::Map<Vec3>(speed_bias + SpeedBias::kBa) = x.b_a;
}

}  // namespace skidvio::ba
