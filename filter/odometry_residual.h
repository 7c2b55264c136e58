#pragma once
/// Residual and Jacobians of the ICR odometry constraint between two clones
/// (DESIGN.md section 6; derivation in docs/odometry_constraint.md).
///
///   R_G_O = R_G_I R_I_O,  p_G_O = p_G_I + R_G_I p_I_O
///   dR_h = R_G_O0^T R_G_O1,  dp_h = R_G_O0^T (p_G_O1 - p_G_O0)
///   r = [ Log(dR~(xi)^T dR_h) ; dp_h - dp~(xi) ]
///
/// where (dR~, dp~) is the preintegrated increment, moved to first order from
/// its linearization point xi_lin to xi through its 6x5 Jacobian:
///   dR~(xi) = dR~ Exp(J_theta (xi - xi_lin)),  dp~(xi) = dp~ + J_p (xi - xi_lin).
///
/// The increment's Jacobian is evaluated by the updater at denoised speeds
/// (odometry_preintegrator.h denoisedXiJacobian), not at the noisy samples.
///
/// Clones are IMU poses with the error [dtheta; dp] of core/pose.h.
#include "core/pose.h"
#include "filter/odometry_preintegrator.h"

namespace skidvio {

struct OdometryResidual {
  Vec6 r = Vec6::Zero();            ///< [rotation (rad); position (m)]
  Mat6 H_clone0 = Mat6::Zero();     ///< d r / d [dtheta; dp] of the clone at t_begin
  Mat6 H_clone1 = Mat6::Zero();     ///< d r / d [dtheta; dp] of the clone at t_end
  Mat65 H_xi = Mat65::Zero();       ///< d r / d xi
};

/// Evaluates the residual at the current estimates; Jacobians optional.
/// T_I_O is the odometer frame in the IMU frame (fixed extrinsics).
OdometryResidual odometryResidual(const Pose& T_G_I0, const Pose& T_G_I1, const Pose& T_I_O,
                                  const OdometryIncrement& increment, const Xi& xi, bool with_jacobians = true);

}  // namespace skidvio
