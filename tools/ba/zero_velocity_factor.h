#pragma once
/// The zero-velocity factor of a keyframe made while parked (DESIGN.md
/// section 5; the filter's zero_velocity_update.h as a factor): the velocity
/// in I is zero and the gyro reads only its bias,
///   r = [ R_G_I^T v_G_I / sigma_v ; (b_g - mean_w_m) / sigma_g ].
/// Parameters: pose, speed_bias.
#include <ceres/sized_cost_function.h>

#include "core/types.h"

namespace skidvio::ba {

class ZeroVelocityFactor : public ceres::SizedCostFunction<6, 7, 9> {
 public:
  /// mean_w_m: the mean gyro reading over the still window (rad/s).
  ZeroVelocityFactor(const Vec3& mean_w_m, double sigma_velocity, double sigma_gyro)
      : mean_w_m_(mean_w_m), inv_sigma_v_(1.0 / sigma_velocity), inv_sigma_g_(1.0 / sigma_gyro) {}
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  Vec3 mean_w_m_;
  double inv_sigma_v_, inv_sigma_g_;
};

}  // namespace skidvio::ba
