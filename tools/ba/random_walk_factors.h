#pragma once
/// The random walks between consecutive keyframes (docs/ba.md "Random walks").
///
/// xi (the paper's formulation, DESIGN.md section 3): one xi per keyframe,
///   r = (xi_j - xi_i) / sqrt(sigma_xi^2 dt + sigma_release^2)   per component
/// (sigma_release = 0 but across a detected terrain change).
/// Ground manifold m (DESIGN.md section 7): each keyframe has its own anchor
/// A_k (filter/manifold_anchor.h); m_i is moved exactly into A_j's coordinates:
///   r = (m_j - shiftManifoldOrigin(m_i, p_G_Aj - p_G_Ai)) / sigma,
///   sigma^2 = sigma_t^2 dt + sigma_d^2 d   (per time and per distance driven).
#include <ceres/sized_cost_function.h>

#include "core/types.h"
#include "filter/manifold_anchor.h"

namespace skidvio::ba {

/// Parameters: xi_i, xi_j.
class XiRandomWalkFactor : public ceres::SizedCostFunction<5, 5, 5> {
 public:
  /// sigma_per_sqrt_s: xi's random-walk density (PropagatorParams::sigma_xi_rw); every entry > 0.
  XiRandomWalkFactor(const Vec5& sigma_per_sqrt_s, double dt_s, const Vec5& extra_sigma = Vec5::Zero());
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  Vec5 inv_sigma_;
};

/// Parameters: m_i, m_j.
class ManifoldRandomWalkFactor : public ceres::SizedCostFunction<6, 6, 6> {
 public:
  /// delta_A = p_G_Aj - p_G_Ai; sigma (per component) > 0.
  ManifoldRandomWalkFactor(const Vec3& delta_A, const Vec6& sigma);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  Vec3 delta_A_;
  Vec6 inv_sigma_;
};

}  // namespace skidvio::ba
