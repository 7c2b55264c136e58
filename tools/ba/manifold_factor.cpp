#include "tools/ba/manifold_factor.h"

#include "tools/ba/ba_parameters.h"
#include "tools/ba/factor_jacobians.h"

namespace skidvio::ba {

ManifoldFactor::ManifoldFactor(const Pose& T_I_O, const ManifoldAnchor& anchor, double sigma_position_m,
                               double sigma_normal_rad)
    : T_I_O_(T_I_O), anchor_(anchor), inv_sigma_(1.0 / sigma_position_m, 1.0 / sigma_normal_rad, 1.0 / sigma_normal_rad) {}

bool ManifoldFactor::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const Pose T_G_I = poseFromParams(parameters[0]);
  const Vec6 m = Eigen::Map<const Vec6>(parameters[1]);
  const ManifoldResidual res = manifoldResidual(T_G_I, T_I_O_, m, anchor_, jacobians != nullptr);
  Eigen::Map<Vec3>{residuals} = inv_sigma_.cwiseProduct(res.r);
  if (!jacobians) return true;
  const Mat3 W = inv_sigma_.asDiagonal();
  setPoseJacobian<3>(jacobians[0], W * res.H_clone);
  setJacobian<3, 6>(jacobians[1], W * res.H_m);
  return true;
}

}  // namespace skidvio::ba
