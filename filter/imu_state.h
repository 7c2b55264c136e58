#pragma once
/// The IMU part of the filter state: its mean, its 15-dim error vector and the
/// boxplus/boxminus pair that connects them (DESIGN.md sections 1 and 4;
/// docs/filter_state.md).
///
/// Error state, in this order (offsets in ImuErr):
///   [dtheta (3), dp_G_I (3), dv_G_I (3), db_g (3), db_a (3)]
/// with the rotation perturbed on the right, R_G_I = R_hat Exp(dtheta)
/// (dtheta in frame I), and every vector additive. The first six entries are
/// the pose tangent [dtheta; dp] of core/pose.h, so a clone's error is exactly
/// the IMU pose error at cloning time.
#include "core/pose.h"
#include "core/types.h"

namespace skidvio {

using Vec15 = Eigen::Matrix<double, 15, 1>;
using Mat15 = Eigen::Matrix<double, 15, 15>;

/// Offsets of the IMU error-state components; code never says block(9, 0, 3, 1).
struct ImuErr {
  static constexpr int kTheta = 0;  ///< dtheta, rad, in I (right perturbation)
  static constexpr int kPos = 3;    ///< dp_G_I, m, in G
  static constexpr int kVel = 6;    ///< dv_G_I, m/s, in G
  static constexpr int kBg = 9;     ///< db_g, rad/s
  static constexpr int kBa = 12;    ///< db_a, m/s^2
  static constexpr int kPoseDim = 6;
  static constexpr int kDim = 15;
};
static_assert(ImuErr::kTheta == kPoseRotOffset && ImuErr::kPos == kPosePosOffset,
              "the IMU pose error must be laid out like the Pose tangent [dtheta; dp]");

/// Mean of the IMU state at one time.
struct ImuState {
  Mat3 R_G_I = Mat3::Identity();  ///< rotates I into G
  Vec3 p_G_I = Vec3::Zero();      ///< IMU origin in G, m
  Vec3 v_G_I = Vec3::Zero();      ///< IMU velocity in G, m/s
  Vec3 b_g = Vec3::Zero();        ///< gyro bias, rad/s (w_m = w_I + b_g + n_g)
  Vec3 b_a = Vec3::Zero();        ///< accelerometer bias, m/s^2

  /// T_G_I, the pose a clone copies.
  Pose pose() const { return Pose(R_G_I, p_G_I); }
};

/// x [+] d: R Exp(d_theta), p + d_p, v + d_v, b_g + d_bg, b_a + d_ba.
ImuState boxplus(const ImuState& x, const Vec15& delta);

/// boxminus(boxplus(x0, d), x0) == d: [Log(R0^T R1); p1 - p0; v1 - v0; ...].
Vec15 boxminus(const ImuState& x1, const ImuState& x0);

}  // namespace skidvio
