#pragma once
/// The ICR odometry EKF update between two consecutive clones (DESIGN.md
/// section 6, docs/odometry_constraint.md): preintegrate the wheel speeds
/// with the current xi, compare with the clones' relative pose through T_I_O,
/// chi-square gate (a slip burst is rejected, not absorbed), update clones and
/// xi together.
#include <limits>
#include <vector>

#include "filter/chi_square.h"
#include "filter/odometry_preintegrator.h"
#include "filter/state.h"
#include "filter/xi_step_detector.h"

namespace skidvio {

struct OdometryUpdateOptions {
  OdometryNoise noise;
  double chi2_multiplier = 1.0;  ///< scales the 95% threshold (6 dof)
  /// Wheel-sample spacing (s) above which the interval is not used.
  double max_sample_gap_s = 0.1;
  /// Terrain change: after this many consecutive rejections the wheels
  /// disagree for longer than a slip burst lasts, so xi is let free again
  /// (its variance grows by (xi_release_sigma)^2) and the gate is retried.
  /// 0 disables it.
  /// 2, not 3: a terrain step of alpha (8 % on short seed 2) makes the gate
  /// reject only every other interval, so 3 in a row came 6 s late while the
  /// wrong alpha was applied (20 seeds of short: position NEES 8.1 -> 5.2;
  /// paper-loop 5 seeds: drift 1.21 -> 0.91 %).
  int release_xi_after_rejections = 2;
  Vec5 xi_release_sigma = (Vec5() << 0.02, 0.05, 0.05, 0.05, 0.05).finished();
  /// First-estimate Jacobians: H at the clones' first estimates (the IMU
  /// poses when they were cloned), as the IMU propagation and the MSCKF
  /// linearize, so that no update gains information along the unobservable
  /// yaw and position directions; the residual stays at the current estimates.
  bool use_fej = true;
  /// Evaluate the increment's d/dxi at the interval's mean wheel speeds,
  /// shifted to turn by the clones' yaw, rather than at the noisy samples
  /// (odometry_preintegrator.h denoisedXiJacobian): without it wheel noise
  /// biases xi (errors in variables; docs/odometry_constraint.md).
  bool denoised_xi_jacobian = true;
  /// With the denoised Jacobian: remove from each update the bias that the
  /// interval's mean-speed noise, shared by d/dxi and the residual, gives it
  /// to first order (common_mode_speed_bias.h): without it the track scales
  /// alpha shrink wherever little else pins them.
  bool common_mode_bias_compensation = true;
  /// Remove the update's first-order bias from the error of the clones' yaw,
  /// which the denoised d/dxi turns its speeds by (yaw_target_bias.h): with a
  /// noisy gyroscope and precise wheels it shrinks the ICR positions |Y_l|,
  /// |Y_r|. Off by default: on 50 drawn robots with a camera it made the
  /// drift worse (0.915 -> 0.998 %, docs/robots.md "Session 15").
  bool yaw_target_bias_compensation = false;
  /// Windowed terrain-step detector on the planar rows (xi_step_detector.h):
  /// a shift of xi that persists over the window, not a slip burst, inflates
  /// xi's covariance before the interval that completes the window is gated.
  /// window_s = 0 disables it.
  XiStepDetectorOptions xi_step;
};

enum class OdometryUpdateOutcome {
  kApplied,
  kAppliedAfterXiRelease,  ///< applied after a terrain change let xi free
  kGatedOut,
  kSampleGap,
  kNoSamples,
  kUpdateFailed,
};

struct OdometryUpdateStats {
  OdometryUpdateOutcome outcome = OdometryUpdateOutcome::kNoSamples;
  double mahalanobis_sq = 0.0;
  double distance_m = 0.0;
  /// The step detector found a persistent xi shift and inflated xi before the gate.
  bool xi_step = false;
  XiStepDecision xi_step_decision;  ///< the detector's statistics (evaluated = false when off)
  UpdateResult state_update;        ///< what State::update did (kUpdateFailed: describe() for the event)
};

class OdometryUpdater {
 public:
  OdometryUpdater(const OdometryUpdateOptions& options, const Pose& T_I_O);

  /// The white speed noise density measured in the wheel stream
  /// (wheel_noise_meter.h), m/s/sqrt(Hz): the common-mode compensation uses
  /// the smaller of it and the configured one, so that a density raised to
  /// cover smoothing or slip (not white noise) does not overcorrect.
  void setMeasuredSpeedDensity(double density) { measured_speed_density_ = density; }

  /// The wheel-sample spacing above which an interval is not used (s): the
  /// estimator sets it from the measured spacing.
  void setMaxSampleGapS(double max_gap_s) { options_.max_sample_gap_s = max_gap_s; }
  double maxSampleGapS() const { return options_.max_sample_gap_s; }

  /// Uses the interval between the clones at t0 and t1 (both in the state).
  /// Counts consecutive rejections (see release_xi_after_rejections) and
  /// feeds the xi step detector (options.xi_step) with every gated interval.
  /// roll_pitch_per_sqrt_m_floor (rad/sqrt(m)), when larger than
  /// options.noise.roll_pitch_per_sqrt_m, replaces it for this interval: an
  /// interval over an IMU gap, whose tilt nothing else measures
  /// (docs/filter_state.md "IMU gaps").
  OdometryUpdateStats update(State& state, const std::vector<WheelSample>& wheels, TimeNs t0, TimeNs t1,
                             double roll_pitch_per_sqrt_m_floor = 0.0);

 private:
  double measured_speed_density_ = std::numeric_limits<double>::infinity();
  int consecutive_rejections_ = 0;
  OdometryUpdateOptions options_;
  XiStepDetector xi_step_;
  Pose T_I_O_;
  ChiSquareTable chi2_;
  /// Work of update() (no meaning between calls), kept so that a keyframe
  /// allocates nothing once warm: the sizes are the same every time.
  struct Work {
    MatX H, R, HPHt, S, S_released;
    VecX r, bias_correction, term_correction;
    std::vector<StateBlock> blocks;
    ChiSquareWork chi2;
    Eigen::LDLT<MatX> ldlt;
  };
  Work work_;
};

}  // namespace skidvio
