#pragma once
/// The ground-manifold factor of one keyframe (paper eq. manifold and M_r,
/// DESIGN.md section 7): the filter's manifoldResidual
/// (filter/manifold_residual.h), the odometer origin's height above the
/// quadratic surface m and the tilt of its z axis against the surface normal,
/// whitened by [sigma_position, sigma_normal, sigma_normal]. m is expressed
/// about the keyframe's own anchor.
/// Parameters: pose, m.
#include <ceres/sized_cost_function.h>

#include "filter/manifold_residual.h"

namespace skidvio::ba {

class ManifoldFactor : public ceres::SizedCostFunction<3, 7, 6> {
 public:
  ManifoldFactor(const Pose& T_I_O, const ManifoldAnchor& anchor, double sigma_position_m, double sigma_normal_rad);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  Pose T_I_O_;
  ManifoldAnchor anchor_;
  Vec3 inv_sigma_;
};

}  // namespace skidvio::ba
