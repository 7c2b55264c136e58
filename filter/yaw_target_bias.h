#pragma once
/// The bias the odometry update gets from the error of the clones' relative
/// yaw, which the denoised xi Jacobian takes as its yaw target and the
/// residual contains too, and its compensation (docs/odometry_constraint.md
/// "Yaw-target noise").
///
/// The denoised Jacobian (odometry_preintegrator.h) turns the interval's mean
/// speeds by the clones' yaw: with eps the error of that yaw,
///   H_xi = H_xi(0) + G eps,   G = d H_xi / d(target yaw),
/// and eps is a linear function of the state error, eps = e dx with
/// e = a^T (dtheta_1 - dtheta_0) over the clones' rotations (a: O's z axis in
/// I, to first order in the interval's rotation). The residual is
/// r = H dx + noise, so E[r eps] = H P e^T, and the update has the expected
/// extra term
///   E[dx] = -P_(:, xi) G^T S^-1 H P e^T,
/// the common-mode term's form (common_mode_speed_bias.h) with g = H P e^T
/// and unit variance. It matters where the gyro's yaw over an interval is
/// not far more precise than the yaw signal itself: a noisy gyroscope on a
/// gently curving path, where it shrinks |Y_l|, |Y_r| (docs/robots.md
/// "Session 15").
#include <vector>

#include "filter/common_mode_speed_bias.h"
#include "filter/odometry_preintegrator.h"
#include "filter/state.h"

namespace skidvio {

/// d H_xi / d(target yaw) of the denoised Jacobian at `target_yaw_rad`,
/// whose denoised speeds are `o` (denoisedSpeeds at that target), by central
/// differences; H_xi = -d_pose_d_xi, as in odometry_residual.h. Zero for an
/// empty interval.
Mat65 yawTargetJacobianDerivative(const OdometryIncrement& increment, const Vec2& o, double target_yaw_rad);

/// e: the derivative of the yaw of R_O0_O1 = (R_G_I0 R_I_O)^T R_G_I1 R_I_O
/// with respect to the clones' rotation errors (right perturbations in I),
/// exact to first order in the errors: the [dtheta_0, dtheta_1] row (1 x 6).
Eigen::Matrix<double, 1, 6> relativeYawRow(const Mat3& R_G_I0, const Mat3& R_G_I1, const Mat3& R_I_O);

/// The noise in the common-mode form: G, g = H P e^T (the residual's
/// covariance with the yaw error; H over `blocks`, e over the two clones'
/// rotation blocks), variance 1. For commonModeBiasCorrection.
CommonModeSpeedNoise yawTargetNoise(const State& state, const MatX& H, const std::vector<StateBlock>& blocks,
                                    const Clone& c0, const Clone& c1, const Mat3& R_I_O, const Mat65& G);

}  // namespace skidvio
