#include "filter/odometry_updater.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "core/so3.h"
#include "filter/camera_time_offset.h"
#include "filter/common_mode_speed_bias.h"
#include "filter/odometry_residual.h"
#include "filter/yaw_target_bias.h"

namespace skidvio {

OdometryUpdater::OdometryUpdater(const OdometryUpdateOptions& options, const Pose& T_I_O)
    : options_(options), xi_step_(options.xi_step), T_I_O_(T_I_O) {}

OdometryUpdateStats OdometryUpdater::update(State& state, const std::vector<WheelSample>& wheels, TimeNs t0,
                                            TimeNs t1, double roll_pitch_per_sqrt_m_floor) {
  OdometryUpdateStats stats;
  if (wheels.empty()) return stats;
  OdometryNoise noise = options_.noise;
  noise.roll_pitch_per_sqrt_m = std::max(noise.roll_pitch_per_sqrt_m, roll_pitch_per_sqrt_m_floor);
  OdometryIncrement inc = preintegrateWheels(wheels, t0, t1, state.xi(), noise);
  stats.distance_m = inc.distance_m;
  if (inc.max_gap_s > options_.max_sample_gap_s) {
    stats.outcome = OdometryUpdateOutcome::kSampleGap;
    return stats;
  }
  const Clone& c0 = state.clone(t0);
  const Clone& c1 = state.clone(t1);
  std::optional<CommonModeSpeedNoise> common_mode;
  std::optional<Mat65> d_H_xi_d_yaw;  // G of the yaw target's error
  if (options_.denoised_xi_jacobian) {
    // The clones' yaw (gyro-integrated, far less noisy than the wheel yaw)
    // replaces the wheel yaw in d/dxi (docs/odometry_constraint.md).
    const Mat3 R_O0_O1 = (c0.T_G_I.R * T_I_O_.R).transpose() * (c1.T_G_I.R * T_I_O_.R);
    if (inc.t_end_ns > inc.t_begin_ns) {
      // The denoised speeds once, for the Jacobian and its common-mode noise.
      const double target_yaw = Log(R_O0_O1)(2);
      const Vec2 o = denoisedSpeeds(wheels, inc, target_yaw);
      if (options_.yaw_target_bias_compensation) d_H_xi_d_yaw = yawTargetJacobianDerivative(inc, o, target_yaw);
      inc.d_pose_d_xi = constantSpeedIncrement(inc, o).d_pose_d_xi;
      if (options_.common_mode_bias_compensation)
        common_mode = commonModeSpeedNoise(inc, o, std::min(noise.speed_density, measured_speed_density_));
    }
  }
  OdometryResidual res = odometryResidual(c0.T_G_I, c1.T_G_I, T_I_O_, inc, state.xi(), !options_.use_fej);
  if (options_.use_fej) {
    // Jacobians at the first estimates, residual at the current ones. Mixing
    // current-estimate Jacobians here with FEJ propagation made the filter
    // gain spurious yaw information (wheel-inertial orientation NEES ~2500).
    const Vec6 r = res.r;
    res = odometryResidual(c0.T_G_I_fej, c1.T_G_I_fej, T_I_O_, inc, state.xi());
    res.r = r;
  }

  // Kept storage (work_): same sizes every keyframe, so no allocation once warm.
  MatX& H = work_.H;
  std::vector<StateBlock>& blocks = work_.blocks;
  blocks.assign({c0.block(), c1.block(), State::xiBlock()});
  // The wheels drive between the keys, not the capture times: a t_d column.
  const bool key_time_column = needsKeyTimeColumn(state, blocks);
  H.resize(6, 6 + 6 + 5 + (key_time_column ? 1 : 0));
  H.leftCols(6 + 6 + 5) << res.H_clone0, res.H_clone1, res.H_xi;
  if (key_time_column) fillKeyTimeColumn(state, H, blocks);
  MatX& R = work_.R;
  R = inc.covariance;
  MatX& S = work_.S;
  state.projectCovariance(H, blocks, work_.HPHt);
  S = work_.HPHt + R;
  if (xi_step_.enabled()) {
    // The residual's covariance without xi's part: xi's error is common to
    // every interval of the window, so the detector treats it apart.
    MatX H_clones(6, 12);
    H_clones << res.H_clone0, res.H_clone1;
    std::vector<StateBlock> clone_blocks = {c0.block(), c1.block()};
    addKeyTimeColumn(state, H_clones, clone_blocks);
    const MatX N = state.projectCovariance(H_clones, clone_blocks) + R;
    // Planar rows: yaw, x, y of the increment.
    constexpr int yaw = kPoseRotOffset + 2, x = kPosePosOffset;
    const Vec3 r_planar(res.r(yaw), res.r(x), res.r(x + 1));
    Mat3 N_planar;
    Mat35 H_xi_planar;
    const int rows[3] = {yaw, x, x + 1};
    for (int i = 0; i < 3; ++i) {
      H_xi_planar.row(i) = res.H_xi.row(rows[i]);
      for (int j = 0; j < 3; ++j) N_planar(i, j) = N(rows[i], rows[j]);
    }
    const XiStepDecision step = xi_step_.add(t1, r_planar, N_planar, H_xi_planar, state.xi(),
                                             state.covarianceOf({State::xiBlock()}));
    stats.xi_step_decision = step;
    if (step.step) {
      const Vec5 sigma_step =
          options_.xi_step.inflation_scale > 0.0
              ? Vec5((options_.xi_step.inflation_scale * step.xi_shift.cwiseAbs()).cwiseMin(options_.xi_release_sigma))
              : options_.xi_release_sigma;
      Vec5 var_step = sigma_step.cwiseProduct(sigma_step);
      for (int i = 0; i < 5; ++i)
        if (std::abs(step.shift_z(i)) < options_.xi_step.min_shift_z) var_step(i) = 0.0;
      state.addProcessNoise(State::xiBlock(), var_step);
      state.projectCovariance(H, blocks, work_.HPHt);
      S = work_.HPHt + R;
      xi_step_.reset();
      stats.xi_step = true;
    }
  }
  ChiSquareTest gate = chiSquareTest(res.r, S, chi2_, options_.chi2_multiplier, &work_.chi2);
  stats.mahalanobis_sq = gate.mahalanobis_squared;
  bool released = false;
  if (!gate.passed && options_.release_xi_after_rejections > 0 &&
      consecutive_rejections_ + 1 >= options_.release_xi_after_rejections) {
    // Try the release on the gate first; inflate xi only if it makes the
    // constraint acceptable. (Inflating unconditionally re-added the release
    // noise at every further rejection, so xi's variance grew without bound
    // during any long rejection streak and xi wandered far from the truth.)
    const Vec5 var_release = options_.xi_release_sigma.array().square().matrix();
    MatX& S_released = work_.S_released;
    S_released = S;
    S_released.noalias() += res.H_xi * var_release.asDiagonal() * res.H_xi.transpose();
    const ChiSquareTest retry = chiSquareTest(res.r, S_released, chi2_, options_.chi2_multiplier, &work_.chi2);
    if (retry.passed) {
      state.addProcessNoise(State::xiBlock(), var_release);
      gate = retry;
      released = true;
    }
  }
  if (!gate.passed) {
    ++consecutive_rejections_;
    stats.outcome = OdometryUpdateOutcome::kGatedOut;
    return stats;
  }
  consecutive_rejections_ = 0;
  // State::update takes r = z - h(x) ~ H dx. Our residual is h - z (DESIGN.md
  // section 6: predicted from the clones minus measured by the wheels) and H
  // is its derivative, so the update gets -r.
  VecX& r = work_.r;
  r = -res.r;
  // Taken from P and S before the update (S again: a xi release above changed P), applied after it.
  const bool compensate = common_mode || d_H_xi_d_yaw;
  if (compensate) {
    if (released) {
      state.projectCovariance(H, blocks, work_.HPHt);
      S = work_.HPHt + R;
    }
    const auto P_x_xi = state.covariance().middleCols(State::xiBlock().offset, StateLayout::kXiDim);
    work_.bias_correction.setZero(state.dim());
    if (common_mode) {
      commonModeBiasCorrection(P_x_xi, S, *common_mode, work_.term_correction, &work_.ldlt);
      work_.bias_correction += work_.term_correction;
    }
    if (d_H_xi_d_yaw) {
      const CommonModeSpeedNoise yaw = yawTargetNoise(state, H, blocks, c0, c1, T_I_O_.R, *d_H_xi_d_yaw);
      commonModeBiasCorrection(P_x_xi, S, yaw, work_.term_correction, &work_.ldlt);
      work_.bias_correction += work_.term_correction;
    }
  }
  stats.state_update = state.update(H, blocks, r, R);
  const bool updated = stats.state_update.ok();
  if (updated && compensate) state.boxplusInPlace(work_.bias_correction);
  stats.outcome = !updated                            ? OdometryUpdateOutcome::kUpdateFailed
                  : released                          ? OdometryUpdateOutcome::kAppliedAfterXiRelease
                                                      : OdometryUpdateOutcome::kApplied;
  return stats;
}

}  // namespace skidvio
