#pragma once
/// The ground-manifold EKF update (DESIGN.md section 7, paper eq. manifold
/// and M_r; docs/ground_manifold.md): each clone's odometer pose is
/// constrained to the quadratic surface m (position, 1 row) and its z axis to
/// the surface normal (2 rows), chi-square gated, one 3-row update of the
/// clone and m together. The updater owns the anchor of m and moves it with
/// the robot (maybeReanchor), transforming m and its covariance exactly.
///
/// Use from the estimator, with options.enabled:
///   1. at initialization: prior = updater.initialize(T_G_O); StateInit gets
///      use_manifold = true, m = prior.m, P_m = prior.P_m (also after a
///      covariance reset, with the current T_G_O);
///   2. per keyframe, once the new clone exists (after the odometry update):
///      updater.update(state, t_clone, T_I_O), then
///      updater.maybeReanchor(state, p_G_O of that clone).
/// Each clone is used once: a clone time not after the last one used is refused.
/// The random walk of m is options.sigma_rw_per_sqrt_s (per sqrt(s)) plus
/// options.sigma_rw_per_sqrt_m (per sqrt(m) driven), added before each
/// clone's update in the coordinates of the current anchor; with
/// options.adaptive_walk the curvature and slope rows are scaled by
/// ManifoldAdaptiveWalk (docs/ground_manifold.md "Adaptive walk").
#include "core/pose.h"
#include "filter/chi_square.h"
#include "filter/manifold_adaptive_walk.h"
#include "filter/manifold_anchor.h"
#include "filter/state.h"

namespace skidvio {

struct ManifoldOptions {
  bool enabled = true;
  /// Height of the odometer origin above the surface, 1 sigma, m: ground
  /// roughness plus the quadratic's model error over the window.
  double sigma_position_m = 0.02;
  /// Tilt of the robot's z axis against the surface normal, 1 sigma, rad
  /// (per horizontal axis): suspension, track sinkage, model error.
  double sigma_normal_rad = 0.02;
  /// Horizontal distance of the robot from the anchor (m) beyond which the
  /// anchor moves to the robot.
  double reanchor_distance_m = 2.0;
  /// Prior of m at the anchor (the robot's start position, on the ground):
  /// mean A = 0, c = 0 (the surface through the robot's odometer origin),
  /// B = the slope normal to the robot's z axis when prior_slope_from_attitude,
  /// else 0 (level ground). Independent sigmas:
  bool prior_slope_from_attitude = true;
  double prior_sigma_curvature = 0.05;  ///< a1, a2, a3, 1/m
  double prior_sigma_slope = 0.1;       ///< b1, b2 (dimensionless, ~ rad)
  double prior_sigma_offset_m = 0.05;   ///< c, m
  double chi2_multiplier = 1.0;         ///< scales the 95% threshold (3 dof)
  /// Random walk of m per distance driven (units of m per sqrt(metre)), added
  /// before each clone's update for the horizontal distance since the last
  /// clone used: the terrain changes with distance, not time. Adds to the
  /// per-time sigma_rw_per_sqrt_s; zero = off.
  Vec6 sigma_rw_per_sqrt_m = Vec6::Zero();
  /// Random walk of m per time (units of m per sqrt(s)), added before each
  /// clone's update for the time since the last clone used (m is constant
  /// between clones, so the propagator adds none), scalable by adaptive_walk;
  /// zero = off. YAML `random_walk_per_sqrt_s`. 1e-2 (was 1e-3): real ground
  /// is no quadric held for minutes. On the Husky bag 1e-3 cost 6 m against
  /// GPS (8.8 m, 3.4 m with 1e-2); on 60 untuned simulated seeds it is neutral
  /// (docs/ground_manifold.md "Walk on real ground").
  Vec6 sigma_rw_per_sqrt_s = Vec6::Constant(1e-2);
  /// Scales the curvature and slope rows (a1..a3, b1, b2) of both walks by
  /// ManifoldAdaptiveWalk::scale(): min_scale on plane-like ground, 1 where
  /// the innovations show the terrain changing (issue #6). c's walk is not
  /// scaled. enabled = false: scale 1 always (the walk as configured).
  ManifoldAdaptiveWalkOptions adaptive_walk;
  /// Remove from the clone Jacobian its columns along the robot's global
  /// horizontal position and yaw (manifoldCloneJacobianWithoutGlobalXyYaw):
  /// the surface is estimated from the same trajectory and anchored at the
  /// estimate, so it carries no information on them; with the full Jacobian,
  /// evaluated at a moving m_hat, the filter gains spurious yaw and x, y
  /// information (docs/ground_manifold.md "Consistency").
  bool remove_global_xy_yaw = true;
  /// After this many consecutive clones rejected by the gate, m is forgotten
  /// and restarted from the prior at the current clone (manifoldPrior: anchor
  /// at its odometer origin, cross covariances zero). Without it a wrong m
  /// never recovers: rejected clones do not correct it and each re-anchoring
  /// extrapolates its curvature further (B' = B + A d). 0 = never (default:
  /// measured mixed on the simulator, docs/ground_manifold.md "Gate").
  int reset_after_gated = 0;
  /// Terrain change: when the gate rejects a clone, retry it with m's
  /// covariance inflated by the prior variances (prior_sigma_*: past a change
  /// of slope the ground ahead is as unknown as at the start) and, if the
  /// retry passes, keep the inflation and apply the update. Without it, a
  /// slope change faster than the random walk locks the constraint out: the
  /// rejected clones never correct m and each re-anchoring carries the wrong
  /// surface on (hills: 51 of 971 clones gated, 47 of them the last 50 of the
  /// run; terrain-tour: 98 %). A pose far off any plausible surface (a lifted
  /// track, 1 m) still fails the retry and is rejected, m untouched.
  bool release_on_terrain_change = true;
};

/// The prior for StateInit (m, P_m) and the anchor it is expressed in.
struct ManifoldPrior {
  Vec6 m = Vec6::Zero();
  Mat6 P_m = Mat6::Identity();
  ManifoldAnchor anchor;
};

/// The prior of the options at the robot pose T_G_O (see ManifoldOptions).
/// Throws std::invalid_argument on a non-positive sigma or a robot whose z
/// axis is not upward.
ManifoldPrior manifoldPrior(const Pose& T_G_O, const ManifoldOptions& options);

/// H_clone (3x6, columns [dtheta; dp] of a clone, right perturbation) with
/// the directions of a global translation in x, y and a global rotation about
/// G's z axis removed: the dp_x, dp_y columns are zeroed and the rotation
/// columns are projected onto the complement of R_G_I^T e3 (the yaw axis in
/// the clone's frame). Then H N = 0 for N = [0; e_x], [0; e_y] and
/// [R_G_I^T e3; e3 x p] at every linearization point, the same directions
/// as the other updates' (m not involved), so a moving m_hat cannot create
/// information on x, y or yaw (an observability-constrained Jacobian).
Mat36 manifoldCloneJacobianWithoutGlobalXyYaw(const Mat36& H_clone, const Mat3& R_G_I);

enum class ManifoldUpdateOutcome {
  kApplied,
  kGatedOut,      ///< rejected by the chi-square gate (the clone counts as used)
  kDisabled,      ///< options.enabled is false or the state has no manifold
  kAlreadyUsed,   ///< clone time not after the last one used
  kUpdateFailed,  ///< State::update refused (see the state's status)
};

struct ManifoldUpdateStats {
  ManifoldUpdateOutcome outcome = ManifoldUpdateOutcome::kDisabled;
  /// The gate's rejection was the reset_after_gated-th in a row: m restarted from its prior here.
  bool reset = false;
  /// The gate rejected the clone, the retry with m released passed
  /// (release_on_terrain_change): m's covariance was inflated, the update applied.
  bool released = false;
  double mahalanobis_sq = 0.0;  ///< of the first gate (before any release)
  /// Scale of the curvature and slope walk added before this clone (1 without adaptive_walk).
  double walk_scale = 1.0;
  /// The adaptive walk's windowed statistic after this clone (0 without adaptive_walk).
  double walk_statistic = 0.0;
  /// The constraint values before the update, [height (m); tilt (2, rad)].
  Vec3 residual = Vec3::Zero();
  UpdateResult state_update;  ///< what State::update did (kUpdateFailed: describe() for the event)
};

class ManifoldUpdater {
 public:
  /// Throws std::invalid_argument on non-positive sigmas, distance or multiplier.
  explicit ManifoldUpdater(const ManifoldOptions& options);

  const ManifoldOptions& options() const { return options_; }
  bool enabled() const { return options_.enabled; }

  /// Sets the anchor at the robot's odometer origin and returns the prior of
  /// m there (manifoldPrior). Call before building the State.
  ManifoldPrior initialize(const Pose& T_G_O);

  /// The manifold constraints of the clone at clone_time (which must be in
  /// the state), after the per-distance random walk of m since the last clone
  /// used. T_I_O: the odometer frame in the IMU frame.
  ManifoldUpdateStats update(State& state, TimeNs clone_time, const Pose& T_I_O);

  /// When p_G_O (the robot's odometer origin, G) is more than
  /// reanchor_distance_m from the anchor horizontally, moves the anchor there
  /// (reanchorManifold) and calls State::reparameterizeManifold. Returns
  /// whether it re-anchored; does nothing when disabled.
  bool maybeReanchor(State& state, const Vec3& p_G_O);

  const ManifoldAnchor& anchor() const { return anchor_; }
  long reanchorCount() const { return reanchor_count_; }
  /// Restarts of m after reset_after_gated consecutive rejections.
  long resetCount() const { return reset_count_; }
  /// Terrain changes: clones applied after m was released (release_on_terrain_change).
  long releaseCount() const { return release_count_; }
  /// The adaptive walk's current scale of the curvature and slope walk (1 when it is off).
  double walkScale() const { return options_.adaptive_walk.enabled ? adaptive_walk_.scale() : 1.0; }

 private:
  ManifoldOptions options_;
  ChiSquareTable chi2_;
  /// Work of update() (no meaning between calls), kept so that a keyframe
  /// allocates nothing once warm: the sizes are the same every time.
  struct Work {
    MatX H, R, HPH, S;
    VecX r;
    std::vector<StateBlock> blocks;
    ChiSquareWork chi2;
  };
  Work work_;
  ManifoldAnchor anchor_;
  ManifoldAdaptiveWalk adaptive_walk_;
  bool any_used_ = false;
  TimeNs last_used_ns_ = 0;
  Vec3 last_p_G_O_ = Vec3::Zero();  ///< odometer origin of the last clone used (its estimate then)
  long reanchor_count_ = 0;
  int consecutive_gated_ = 0;
  long reset_count_ = 0;
  long release_count_ = 0;
};

}  // namespace skidvio
