#pragma once
/// The two ground-manifold pseudo-measurements of one clone (DESIGN.md
/// section 7, paper eq. manifold and M_r; derivation in docs/ground_manifold.md).
///
/// The clone is an IMU pose T_G_I with error [dtheta; dp] (R_G_I = R_hat
/// Exp(dtheta), p additive). The odometer pose is
///   R_G_O = R_G_I R_I_O,  p_G_O = p_G_I + R_G_I p_I_O,  q = p_G_O - p_G_A = [s; w].
/// The constraint values, zero on the surface with the robot's z axis along
/// the normal (manifold_surface.h):
///   r_p = M(q) = 1/2 s^T A s + B^T s + w + c                  (m, vertical distance)
///   r_n = [first two rows of] [R_G_O e3]x g / |g|,  g = [A s + B; 1]   (rad, to first order)
/// The gradient is normalized (unlike the paper's M_r, whose rows scale with
/// |g| = 1/cos(slope)), so n x g/|g| has norm sin(tilt), the tilt between the
/// robot's z axis and the surface normal: sigma_normal is in radians on every
/// hill. Keeping the paper's first two rows drops the vertical component of
/// that vector: a tilt about the level axis of the slope shows in full, one
/// about the uphill axis scaled by cos(slope) (0.98 at 10 deg); tested in
/// test/filter/manifold_test.cpp.
#include "core/pose.h"
#include "filter/manifold_anchor.h"
#include "filter/manifold_surface.h"

namespace skidvio {

struct ManifoldResidual {
  /// Constraint values h(x) = [r_p (m); r_n (2, rad)]. The pseudo-measurement
  /// is z = 0, so the EKF innovation is z - h = -r.
  Vec3 r = Vec3::Zero();
  Mat36 H_clone = Mat36::Zero();  ///< d r / d [dtheta; dp] of the clone (IMU pose)
  Mat36 H_m = Mat36::Zero();      ///< d r / d m
};

/// Row offsets in ManifoldResidual::r.
struct ManifoldRow {
  static constexpr int kPosition = 0;  ///< r_p, 1 row
  static constexpr int kNormal = 1;    ///< r_n, 2 rows
  static constexpr int kDim = 3;
};

/// Evaluates the constraints at the given estimates; Jacobians optional.
/// T_I_O: odometer frame in the IMU frame; m in the coordinates of `anchor`.
ManifoldResidual manifoldResidual(const Pose& T_G_I, const Pose& T_I_O, const Vec6& m, const ManifoldAnchor& anchor,
                                  bool with_jacobians = true);

}  // namespace skidvio
