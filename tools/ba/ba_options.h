#pragma once
/// The sliding-window BA's own knobs (config section `ba:`, docs/config.md and
/// docs/ba.md). Everything it shares with the filter (noises, xi prior and
/// walk, keyframe policy, manifold, zero-velocity sigmas, modes) comes from
/// the `filter:` section, so one config drives both estimators.
/// No Ceres here: the config layer reads these without the BA being built.
namespace skidvio::ba {

enum class RobustLoss { kNone, kHuber, kCauchy };

struct BaOptions {
  /// Keyframes in the window; beyond it the oldest is marginalized into the
  /// prior. 15: the most accurate of 6, 10, 15 on the tuning seeds 50-53 of
  /// `short` and `hills` (docs/ba.md "Tuning"); 20 was better still on one
  /// seed at 4x the cost of 10.
  int window_keyframes = 15;
  /// Levenberg-Marquardt iterations per keyframe (the solve stops earlier when converged).
  int max_iterations = 10;
  /// Solve the reduced camera system (after the landmarks' Schur complement)
  /// with a sparse Cholesky factorization instead of a dense one: the
  /// keyframes form a chain (IMU, odometry, walks), so it pays from a window
  /// of ~10 keyframes on.
  bool sparse_schur = true;
  /// Robust loss of the reprojection factors and its scale in pixels.
  RobustLoss reprojection_loss = RobustLoss::kHuber;
  double reprojection_loss_px = 1.0;
  /// Robust loss of the odometry factors, scale in sigmas of the whitened
  /// 6-dof residual, beside the gate below (which rejects the slips). Huber
  /// at 3 sigmas (session 15, docs/ba.md "The odometry loss again"): on seeds
  /// never tuned on, against none, ATE paper-loop 1.260 m against 1.436,
  /// drawn robots 0.454 against 0.489, the Husky bag 4.865 against 5.240 m,
  /// terrain-tour about level (0.672 against 0.691 over seeds 1-20).
  /// (Session 14 had chosen none on its tuning seeds 50-53.)
  RobustLoss odometry_loss = RobustLoss::kHuber;
  double odometry_loss_sigma = 3.0;
  /// The filter's gate on the odometry (filter.odometry.chi2_multiplier x the
  /// 95 % chi-square of 6 dof): the newest interval's factor, beyond it after
  /// the solve, is taken out and the window solved again (a slip burst is
  /// rejected, not down-weighted). When `filter.odometry.release_xi_after_rejections`
  /// intervals in a row are out, the xi walk is released and they are put back.
  /// With the robust loss alone a slip still pulled with 3 sigmas per
  /// interval: on the tuning seeds 50-53 ATE terrain-tour 1.20 -> 0.95 m,
  /// short 0.083 -> 0.071 m, hills unchanged (docs/ba.md "Session 14").
  bool odometry_gate = true;
  /// Robust loss of the xi random-walk factors, scale in sigmas: a terrain
  /// change steps xi by far more than the walk allows between two keyframes
  /// (alphas by up to 0.13 in 0.5 s on `short`); a heavy-tailed walk lets the
  /// window take the step instead of bending the trajectory (the filter
  /// releases xi's covariance for the same reason).
  RobustLoss xi_walk_loss = RobustLoss::kHuber;
  double xi_walk_loss_sigma = 3.0;
  /// Floor of the odometry factor's covariance, 1 sigma on each component (m
  /// and rad, added in quadrature): the wheel noise alone makes the planar
  /// part rank-deficient (lateral and yaw share one noise source), and its
  /// whitening then amplifies a 0.1 mm disagreement into 1000 sigmas.
  double odometry_floor_sigma = 1e-3;
  /// Estimate each landmark's host bearing too ([alpha, beta, rho], the host's
  /// observation a factor with its pixel noise) instead of holding it at the
  /// host's observation (rho alone, as VINS-Mono), which ignores one pixel
  /// noise per landmark: held, the BA's position NEES was 20-27 with the camera
  /// (3.6 without); estimated, 6-11 at better ATE on the tuning seeds 50-53 of
  /// `short` and `hills` (docs/ba.md "Issue 19, third pass").
  bool landmark_bearing = true;
  /// A parked robot gets a keyframe this often (s; at most
  /// filter.keyframe.max_still_interval_s), each with a zero-velocity factor
  /// on the mean gyro of its still window (filter.zupt.still_window_s, 0.5 s:
  /// the windows do not overlap). With one keyframe per 30 s the gyro bias had
  /// one such factor per stop (sigma 5 mrad/s) where the filter makes ten
  /// zero-velocity updates a second, and the window took the yaw a
  /// too-wide track gives the first turns from the bias instead (wheel-inertial
  /// hills seed 51: b_gz 1.81 -> 1.31 mrad/s when the robot set off after 4 s
  /// at rest, the filter's 1.83; docs/ba.md "Tuning").
  double still_keyframe_interval_s = 0.5;
  /// A track becomes a landmark once it has this many keyframe observations
  /// and triangulates (the filter's triangulation and its checks).
  int min_observations = 3;
  /// After a solve, an observation whose reprojection error exceeds this is removed (px).
  double max_reprojection_error_px = 4.0;
  /// Re-preintegrate an IMU factor when its start biases moved from the
  /// linearization biases by more than these (rad/s, m/s^2), and an odometry
  /// factor when its xi moved by more than this (max over the components).
  double relinearize_gyro_bias = 2e-3;
  double relinearize_accel_bias = 2e-2;
  double relinearize_xi = 1e-3;
  /// Keep the prior's linearization point of a block through later
  /// marginalizations (first-estimate Jacobians); false: every
  /// marginalization re-linearizes the prior at the current estimates (VINS-Mono).
  bool prior_fej = true;
  /// Compute the newest keyframe's pose and xi covariance (pose_cov.csv, xi
  /// sigma) from the window's information after every solve.
  bool covariance = true;
};

}  // namespace skidvio::ba
