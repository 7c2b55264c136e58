#include "tools/ba/random_walk_factors.h"

#include <cmath>

#include "tools/ba/factor_jacobians.h"

namespace skidvio::ba {

XiRandomWalkFactor::XiRandomWalkFactor(const Vec5& sigma_per_sqrt_s, double dt_s, const Vec5& extra_sigma)
    : inv_sigma_((sigma_per_sqrt_s.cwiseAbs2() * std::max(dt_s, 1e-6) + extra_sigma.cwiseAbs2()).cwiseSqrt().cwiseInverse()) {}

bool XiRandomWalkFactor::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const Eigen::Map<const Vec5> xi_i(parameters[0]), xi_j(parameters[1]);
  Eigen::Map<Vec5>{residuals} = inv_sigma_.cwiseProduct(xi_j - xi_i);
  if (!jacobians) return true;
  const Mat5 W = inv_sigma_.asDiagonal();
  setJacobian<5, 5>(jacobians[0], -W);
  setJacobian<5, 5>(jacobians[1], W);
  return true;
}

ManifoldRandomWalkFactor::ManifoldRandomWalkFactor(const Vec3& delta_A, const Vec6& sigma)
    : delta_A_(delta_A), inv_sigma_(sigma.cwiseInverse()) {}

bool ManifoldRandomWalkFactor::Evaluate(double const* const* parameters, double* residuals,
                                        double** jacobians) const {
  const Eigen::Map<const Vec6> m_i(parameters[0]), m_j(parameters[1]);
  Mat6 d_shifted_d_m_i;
  const Vec6 m_i_in_j = shiftManifoldOrigin(m_i, delta_A_, &d_shifted_d_m_i);
  Eigen::Map<Vec6>{residuals} = inv_sigma_.cwiseProduct(m_j - m_i_in_j);
  if (!jacobians) return true;
  const Mat6 W = inv_sigma_.asDiagonal();
  setJacobian<6, 6>(jacobians[0], -W * d_shifted_d_m_i);
  setJacobian<6, 6>(jacobians[1], W);
  return true;
}

}  // namespace skidvio::ba
