#pragma once
/// Zero-velocity update while the robot stands still (DESIGN.md section 5):
/// the velocity is zero (measured in I: R_G_I^T v_G_I = 0) and the gyro reads
/// only its bias (w_m = b_g), so parking neither drifts nor costs clones.
#include <Eigen/Core>

#include "filter/state.h"

namespace skidvio {

struct ZeroVelocityOptions {
  double sigma_velocity = 0.005;  ///< m/s, of the zero-velocity pseudo-measurement
  double sigma_gyro = 0.005;      ///< rad/s, of the mean gyro reading as a bias measurement
  /// A still update whose NIS (6 dof) is above the chi-square quantile at
  /// this probability, while the filter's speed is a divergence by the
  /// health monitor's speed test (DivergenceOptions::speed_abs_m_s against
  /// the wheels' 0), is taken for a divergence, not a measurement (docs/health.md
  /// "A still robot the filter thinks moving").
  double gate_probability = 0.999999;
};

/// r = z - h(x) for z = [0; mean_w_m], h = [R_G_I^T v_G_I; b_g], at the current
/// estimate x; H = dh/d[dtheta; dv_G_I; db_g] (right perturbation of R_G_I),
/// at the first estimate x_fej, so that H annihilates the global yaw
/// direction there (docs/filter_state.md "Zero-velocity update").
struct ZeroVelocityResidual {
  Vec6 r = Vec6::Zero();
  Eigen::Matrix<double, 6, 9> H = Eigen::Matrix<double, 6, 9>::Zero();
};
ZeroVelocityResidual zeroVelocityResidual(const ImuState& x, const ImuState& x_fej, const Vec3& mean_w_m);

/// The update's normalized innovation squared r^T (H P H^T + R)^-1 r (6 dof).
double zeroVelocityNis(const State& state, const Vec3& mean_w_m, const ZeroVelocityOptions& options);

/// Applies the update with mean_w_m, the mean gyro reading over the still window (rad/s).
UpdateResult zeroVelocityUpdate(State& state, const Vec3& mean_w_m, const ZeroVelocityOptions& options);

}  // namespace skidvio
