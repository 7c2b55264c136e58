#include "filter/manifold_updater.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "filter/camera_time_offset.h"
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
  if (o.reset_after_gated < 0) throw std::invalid_argument("manifold options: reset_after_gated must be >= 0");
  if (!o.sigma_rw_per_sqrt_m.allFinite() || (o.sigma_rw_per_sqrt_m.array() < 0.0).any())
    throw std::invalid_argument("manifold options: sigma_rw_per_sqrt_m must be finite and >= 0");
  if (!o.sigma_rw_per_sqrt_s.allFinite() || (o.sigma_rw_per_sqrt_s.array() < 0.0).any())
    throw std::invalid_argument("manifold options: sigma_rw_per_sqrt_s must be finite and >= 0");
}

// A robot tilted more than this from level is not on ground the manifold describes.
constexpr double kMinUpComponent = 0.5;  // cos(60 deg)

// The prior variances of [a1 a2 a3 b1 b2 c] (also the release of a terrain change).
Vec6 priorVariances(const ManifoldOptions& o) {
  Vec6 sigma;
  sigma << o.prior_sigma_curvature, o.prior_sigma_curvature, o.prior_sigma_curvature, o.prior_sigma_slope,
      o.prior_sigma_slope, o.prior_sigma_offset_m;
  return sigma.cwiseAbs2();
}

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
  prior.P_m = priorVariances(options).asDiagonal();
  return prior;
}

Mat36 manifoldCloneJacobianWithoutGlobalXyYaw(const Mat36& H_clone, const Mat3& R_G_I) {
  constexpr int rot = kPoseRotOffset, pos = kPosePosOffset;
  Mat36 H = H_clone;
  // A yaw d_psi about G's z: R_G_I -> Exp(e3 d_psi) R_G_I = R_G_I Exp(R_G_I^T e3 d_psi), p -> p + (e3 x p) d_psi;
  // the position part is horizontal, so zeroing dp_x, dp_y leaves the rotation part R_G_I^T e3.
  const Vec3 yaw_axis_I = R_G_I.transpose() * Vec3::UnitZ();
  H.block<3, 3>(0, rot) = H_clone.block<3, 3>(0, rot) * (Mat3::Identity() - yaw_axis_I * yaw_axis_I.transpose());
  H.block<3, 2>(0, pos).setZero();
  return H;
}

ManifoldUpdater::ManifoldUpdater(const ManifoldOptions& options)
    : options_(options), adaptive_walk_(options.adaptive_walk) {
  validate(options_);
}

ManifoldPrior ManifoldUpdater::initialize(const Pose& T_G_O) {
  ManifoldPrior prior = manifoldPrior(T_G_O, options_);
  anchor_ = prior.anchor;
  adaptive_walk_ = ManifoldAdaptiveWalk(options_.adaptive_walk);  // a new prior: the ground is unknown again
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
  const double distance_m = any_used_ ? (p_G_O - last_p_G_O_).head<2>().norm() : 0.0;
  stats.walk_scale = walkScale();
  if (any_used_) {
    const double dt_s = toSeconds(clone_time - last_used_ns_);
    Vec6 var_walk =
        options_.sigma_rw_per_sqrt_m.cwiseAbs2() * distance_m + options_.sigma_rw_per_sqrt_s.cwiseAbs2() * dt_s;
    var_walk.head<ManifoldParam::kC>() *= stats.walk_scale * stats.walk_scale;  // a1..a3, b1, b2; c unscaled
    if (!var_walk.isZero()) state.addProcessNoise(state.manifoldBlock(), var_walk);
  }
  const ManifoldResidual res = manifoldResidual(clone.T_G_I, T_I_O, state.manifold(), anchor_);
  any_used_ = true;
  last_used_ns_ = clone_time;
  last_p_G_O_ = p_G_O;
  stats.residual = res.r;

  // Kept storage (work_): same sizes every keyframe, so no allocation once warm.
  std::vector<StateBlock>& blocks = work_.blocks;
  blocks.assign({clone.block(), state.manifoldBlock()});
  const bool key_time_column = needsKeyTimeColumn(state, blocks);  // the surface holds the pose at the key
  constexpr int kCols = StateLayout::kCloneDim + StateLayout::kManifoldDim;
  MatX& H = work_.H;
  H.resize(ManifoldRow::kDim, kCols + (key_time_column ? 1 : 0));
  if (options_.remove_global_xy_yaw)
    H.leftCols(kCols) << manifoldCloneJacobianWithoutGlobalXyYaw(res.H_clone, clone.T_G_I.R), res.H_m;
  else
    H.leftCols(kCols) << res.H_clone, res.H_m;
  if (key_time_column) fillKeyTimeColumn(state, H, blocks);
  const double var_p = options_.sigma_position_m * options_.sigma_position_m;
  const double var_n = options_.sigma_normal_rad * options_.sigma_normal_rad;
  MatX& R = work_.R;
  R = Vec3(var_p, var_n, var_n).asDiagonal();
  VecX& r = work_.r;
  r = -res.r;  // z - h(x_hat), z = 0
  MatX& HPH = work_.HPH;
  state.projectCovariance(H, blocks, HPH);
  MatX& S = work_.S;
  S = HPH + R;
  if (options_.adaptive_walk.enabled) {
    adaptive_walk_.addClone(res.r, HPH, distance_m);
    stats.walk_statistic = adaptive_walk_.statistic();
  }
  ChiSquareTest gate = chiSquareTest(r, S, chi2_, options_.chi2_multiplier, &work_.chi2);
  stats.mahalanobis_sq = gate.mahalanobis_squared;
  if (!gate.passed && options_.release_on_terrain_change) {
    // Retry with m released by its prior variances; keep the release only if it explains the clone.
    const Vec6 var_release = priorVariances(options_);
    const Mat36 H_m = H.middleCols<StateLayout::kManifoldDim>(StateLayout::kCloneDim);
    const MatX S_released = S + H_m * var_release.asDiagonal() * H_m.transpose();
    const ChiSquareTest retry = chiSquareTest(r, S_released, chi2_, options_.chi2_multiplier);
    if (retry.passed) {
      state.addProcessNoise(state.manifoldBlock(), var_release);
      gate = retry;
      stats.released = true;
      ++release_count_;
    }
  }
  if (!gate.passed) {
    stats.outcome = ManifoldUpdateOutcome::kGatedOut;
    ++consecutive_gated_;
    const Pose T_G_O = clone.T_G_I * T_I_O;
    if (options_.reset_after_gated > 0 && consecutive_gated_ >= options_.reset_after_gated &&
        T_G_O.R(2, 2) > kMinUpComponent) {
      // Forget m (J = 0 zeroes its rows and columns), then the prior at this clone.
      const ManifoldPrior prior = manifoldPrior(T_G_O, options_);
      state.reparameterizeManifold(Mat6::Zero(), prior.m);
      state.addProcessNoise(state.manifoldBlock(), prior.P_m.diagonal());
      anchor_ = prior.anchor;
      consecutive_gated_ = 0;
      ++reset_count_;
      stats.reset = true;
    }
    return stats;
  }
  consecutive_gated_ = 0;
  stats.state_update = state.update(H, blocks, r, R);
  stats.outcome = stats.state_update.ok() ? ManifoldUpdateOutcome::kApplied : ManifoldUpdateOutcome::kUpdateFailed;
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
