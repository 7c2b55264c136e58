#pragma once
/// Zero-velocity update while the robot stands still (DESIGN.md section 5):
/// v_G_I = 0 and the gyro reads only its bias (w_m = b_g), so parking neither
/// drifts nor costs clones.
#include "filter/state.h"

namespace skidvio {

struct ZeroVelocityOptions {
  double sigma_velocity = 0.005;  ///< m/s, of the zero-velocity pseudo-measurement
  double sigma_gyro = 0.005;      ///< rad/s, of the mean gyro reading as a bias measurement
};

/// Applies the update with mean_w_m, the mean gyro reading over the still window (rad/s).
UpdateResult zeroVelocityUpdate(State& state, const Vec3& mean_w_m, const ZeroVelocityOptions& options);

}  // namespace skidvio
