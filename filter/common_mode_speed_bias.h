#pragma once
#include <Eigen/Cholesky>
/// The bias the odometry update gets from the wheel noise its xi Jacobian
/// shares with its residual, to first order, and its compensation
/// (docs/odometry_constraint.md "Common-mode speed noise").
///
/// The denoised xi Jacobian (odometry_preintegrator.h denoisedXiJacobian) is
/// evaluated at the interval's mean track speeds with their differential set
/// by the clones' yaw, so the differential noise is gone from it but the
/// common-mode noise c of the mean speed (both tracks together) is not: with
/// T the interval and sigma_d the speed noise density, c has variance
/// sigma_c^2 = sigma_d^2 / (2 T). The same c enters the residual. Writing
///   H_xi = H_xi(0) + G c,   r = r(0) + g c   (G = d H_xi / dc, g = d r / dc),
/// the update dx = -P H^T S^-1 r has the expected extra term
///   E[dx] = -P_(:, xi) G^T S^-1 g sigma_c^2,
/// whatever the rest of the state. Its sign makes the track scales alpha
/// shrink (the regressor's noise reads as excitation), a few 1e-4 per update
/// with sigma_c ~ 1 % of the speed, which adds up wherever little else pins
/// the scale: on long straights without a camera, or with a noisy IMU.
#include <vector>

#include "core/sensor_data.h"
#include "filter/odometry_preintegrator.h"

namespace skidvio {

struct CommonModeSpeedNoise {
  Mat65 d_H_xi_d_c = Mat65::Zero();  ///< G: d (odometry residual's d/dxi) / dc
  Vec6 d_r_d_c = Vec6::Zero();       ///< g: d (odometry residual) / dc
  double variance = 0.0;             ///< sigma_c^2, (m/s)^2
};

/// G, g and sigma_c^2 of one increment, at the denoised speeds o (central
/// differences in c). The residual is odometry_residual.h's: H_xi = -d/dxi of
/// the increment and r = (clones) - (increment), to first order.
CommonModeSpeedNoise commonModeSpeedNoise(const OdometryIncrement& increment, const Vec2& o,
                                          double speed_density);

/// The correction that removes E[dx]: + P_x_xi G^T S^-1 g sigma_c^2, where
/// P_x_xi holds the columns of P for xi (every state row) and S is the
/// update's innovation covariance (6x6).
VecX commonModeBiasCorrection(const MatX& P_x_xi, const MatX& S, const CommonModeSpeedNoise& noise);
/// The same into `out` (resized to P_x_xi.rows()), with the factorization of
/// S in `ldlt` when given: kept by the odometry updater, so that a keyframe
/// does not allocate.
void commonModeBiasCorrection(const Eigen::Ref<const MatX>& P_x_xi, const MatX& S, const CommonModeSpeedNoise& noise,
                              VecX& out, Eigen::LDLT<MatX>* ldlt = nullptr);

}  // namespace skidvio
