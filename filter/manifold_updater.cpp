#include "filter/manifold_updater.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "filter/manifold_residual.h"

namespace skidvio {
namespace {

void requirePositive(double value, const char* name) {
  if (!(value > 0.0) || !std::isfinite(value))
    throw std::invalid_argument(std::string("manifold options: ") + name + " must be positive and finite, got " +
                                std::to_string(value));
}

void validate(const ManifoldOptions& o) {
  requirePositive(o.sigma_position_m, "sigma_position_m");
  requirePositive(o.sigma_normal_rad, "sigma_normal_rad");
  requirePositive(o.reanchor_distance_m, "reanchor_distance_m");
  requirePositive(o.prior_sigma_curvature, "prior_sigma_curvature");
  requirePositive(o.prior_sigma_slope, "prior_sigma_slope");
  requirePositive(o.prior_sigma_offset_m, "prior_sigma_offset_m");
  requirePositive(o.chi2_multiplier, "chi2_multiplier");
  if (!o.sigma_rw_per_sqrt_m.allFinite() || (o.sigma_rw_per_sqrt_m.array() < 0.0).any())
    throw std::invalid_argument("manifold options: sigma_rw_per_sqrt_m must be finite and >= 0");
}

// A robot tilted more than this from level is not on ground the manifold describes.
constexpr double kMinUpComponent = 0.5;  // cos(60 deg)

}  // namespace

ManifoldPrior manifoldPrior(const Pose& T_G_O, const ManifoldOptions& options) {
  validate(options);
  using P = ManifoldParam;
  ManifoldPrior prior;
  prior.anchor.p_G_A = T_G_O.p;
  prior.m.setZero();
  if (options.prior_slope_from_attitude) {
    // The plane through the anchor normal to n = R_G_O e3: g = [b1, b2, 1] parallel to n.
    const Vec3 n = T_G_O.R.col(2);
    if (!(n.z() > kMinUpComponent))
      throw std::invalid_argument("manifoldPrior: the robot's z axis is not upward (n_z = " + std::to_string(n.z()) +
                                  ")");
    prior.m(P::kB1) = n.x() / n.z();
    prior.m(P::kB2) = n.y() / n.z();
  }
  Vec6 sigma;
  sigma << options.prior_sigma_curvature, options.prior_sigma_curvature, options.prior_sigma_curvature,
      options.prior_sigma_slope, options.prior_sigma_slope, options.prior_sigma_offset_m;
  prior.P_m = sigma.cwiseAbs2().asDiagonal();
  return prior;
}

ManifoldUpdater::ManifoldUpdater(const ManifoldOptions& options) : options_(options) { validate(options_); }

ManifoldPrior ManifoldUpdater::initialize(const Pose& T_G_O) {
  ManifoldPrior prior = manifoldPrior(T_G_O, options_);
  anchor_ = prior.anchor;
  return prior;
}

ManifoldUpdateStats ManifoldUpdater::update(State& state, TimeNs clone_time, const Pose& T_I_O) {
  ManifoldUpdateStats stats;
  if (!options_.enabled || !state.hasManifold()) return stats;
  if (any_used_ && clone_time <= last_used_ns_) {
    stats.outcome = ManifoldUpdateOutcome::kAlreadyUsed;
    return stats;
  }
  const Clone& clone = state.clone(clone_time);
  const Vec3 p_G_O = clone.T_G_I * T_I_O.p;
  if (any_used_ && !options_.sigma_rw_per_sqrt_m.isZero()) {
    const double distance_m = (p_G_O - last_p_G_O_).head<2>().norm();
    state.addProcessNoise(state.manifoldBlock(), options_.sigma_rw_per_sqrt_m.cwiseAbs2() * distance_m);
  }
  const ManifoldResidual res = manifoldResidual(clone.T_G_I, T_I_O, state.manifold(), anchor_);
  any_used_ = true;
  last_used_ns_ = clone_time;
  last_p_G_O_ = p_G_O;
  stats.residual = res.r;

  MatX H(ManifoldRow::kDim, StateLayout::kCloneDim + StateLayout::kManifoldDim);
  H << res.H_clone, res.H_m;
  const std::vector<StateBlock> blocks = {clone.block(), state.manifoldBlock()};
  const double var_p = options_.sigma_position_m * options_.sigma_position_m;
  const double var_n = options_.sigma_normal_rad * options_.sigma_normal_rad;
  const MatX R = Vec3(var_p, var_n, var_n).asDiagonal();
  const VecX r = -res.r;  // z - h(x_hat), z = 0
  const MatX S = state.projectCovariance(H, blocks) + R;
  const ChiSquareTest gate = chiSquareTest(r, S, chi2_, options_.chi2_multiplier);
  stats.mahalanobis_sq = gate.mahalanobis_squared;
  if (!gate.passed) {
    stats.outcome = ManifoldUpdateOutcome::kGatedOut;
    return stats;
  }
  stats.outcome = state.update(H, blocks, r, R).ok() ? ManifoldUpdateOutcome::kApplied
                                                     : ManifoldUpdateOutcome::kUpdateFailed;
  return stats;
}

bool ManifoldUpdater::maybeReanchor(State& state, const Vec3& p_G_O) {
  if (!options_.enabled || !state.hasManifold()) return false;
  const Vec2 xy = p_G_O.head<2>();
  if ((xy - anchor_.p_G_A.head<2>()).norm() <= options_.reanchor_distance_m) return false;
  const ManifoldReanchoring re = reanchorManifold(state.manifold(), anchor_, xy);
  state.reparameterizeManifold(re.d_new_d_old, re.m);
  anchor_ = re.anchor;
  ++reanchor_count_;
  return true;
}

}  // namespace skidvio
