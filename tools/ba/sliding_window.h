#pragma once
/// The keyframe window of the BA and its optimization (docs/ba.md): the
/// variables of every keyframe (pose, speed and biases, xi, manifold m),
/// the landmarks in inverse depth, the camera time offset t_d (one
/// variable of the window when estimated), the factors between them, one
/// Levenberg-Marquardt solve per keyframe (Ceres), and the marginalization of
/// the oldest keyframe and its landmarks into a dense linear prior.
///
/// Per keyframe k (paper's formulation, DESIGN.md sections 3-8):
///   IMU preintegration factor (k-1, k)       imu_factor.h
///   ICR odometry factor (k-1, k) with xi_k-1  odometry_factor.h
///   xi random walk (k-1, k)                  random_walk_factors.h (mode xi)
///   manifold factor on k, m random walk      manifold_factor.h, random_walk_factors.h
///   zero-velocity factor when parked         zero_velocity_factor.h
///   reprojections of the landmarks seen      reprojection_factor.h (between the
///                                            capture poses with t_d: capture_time_reprojection.h)
/// In the ordinary modes xi is one block shared by the window: constant
/// (ordinary) or moving along the track width (ordinary-b).
#include <ceres/loss_function.h>

#include <deque>
#include <limits>
#include <memory>
#include <optional>
#include <unordered_map>
#include <vector>

#include "filter/estimator_options.h"
#include "filter/manifold_updater.h"
#include "tools/ba/ba_options.h"
#include "tools/ba/ba_parameters.h"
#include "tools/ba/first_estimate_jacobians.h"
#include "tools/ba/imu_factor.h"
#include "tools/ba/linear_prior.h"
#include "tools/ba/manifold_factor.h"
#include "tools/ba/odometry_factor.h"
#include "tools/ba/pose_manifold.h"
#include "tools/ba/random_walk_factors.h"
#include "tools/ba/reprojection_factor.h"
#include "tools/ba/xi_direction_manifold.h"
#include "tools/ba/zero_velocity_factor.h"

namespace skidvio::ba {

/// What the window needs from the configuration (the filter's options and the BA's).
struct WindowOptions {
  BaOptions ba;
  KinematicsMode mode = KinematicsMode::kXi;
  Vec5 sigma_xi_rw = Vec5::Constant(1e-3);  ///< per sqrt(s) (PropagatorParams::sigma_xi_rw)
  OdometryNoise odometry_noise;
  bool denoised_xi_jacobian = true;         ///< OdometryUpdateOptions::denoised_xi_jacobian
  /// OdometryUpdateOptions::common_mode_bias_compensation (with the denoised Jacobian)
  bool common_mode_bias_compensation = true;
  double max_wheel_gap_s = 0.1;             ///< a wheel-sample gap above this skips the odometry factor
  ManifoldOptions manifold;                 ///< enabled, sigmas, random walk
  ZeroVelocityOptions zero_velocity;
  double pixel_sigma = 1.0;                 ///< px
  double focal_px = 1.0;                    ///< converts px to normalized units
  TriangulationOptions triangulation;
  /// t_d, the camera time offset beyond camera.time_offset_s, as a variable
  /// (estimate: filter.camera_time_offset.estimate with the camera on;
  /// capture_time_reprojection.h), its prior sigma and its bound |t_d| <= max_abs_s.
  /// Off unless windowOptions() turns it on.
  CameraTimeOffsetOptions camera_time_offset{/*estimate=*/false};
};

/// The variables and the factors to the previous keyframe of one keyframe.
struct WindowKeyframe {
  TimeNs t_ns = 0;
  double pose[kPoseParamSize] = {0, 0, 0, 1, 0, 0, 0};
  double speed_bias[SpeedBias::kSize] = {};
  double xi[kXiSize] = {};  ///< used in mode xi (the ordinary modes share one block)
  double m[kManifoldSize] = {};
  ManifoldAnchor anchor;
  std::unique_ptr<ImuFactor> imu;            ///< from the previous keyframe
  std::vector<ImuSample> imu_samples;        ///< that interval's, for re-preintegration
  std::unique_ptr<OdometryFactor> odometry;  ///< null without wheel data or across a wheel gap
  /// On the previous keyframe's xi: cancels the odometry factor's common-mode
  /// speed bias (commonModeCompensationGradient); null without it.
  std::unique_ptr<LinearCostTerm> odometry_compensation;
  std::vector<WheelSample> wheel_samples;
  bool odometry_rejected = false;  ///< the factor was taken out by the gate (rejectNewestOdometry)
  std::unique_ptr<XiRandomWalkFactor> xi_walk;
  std::unique_ptr<ManifoldRandomWalkFactor> m_walk;
  std::unique_ptr<ManifoldFactor> manifold;
  std::unique_ptr<ZeroVelocityFactor> zero_velocity;
  std::unordered_map<std::int64_t, Vec2> observations;  ///< undistorted normalized xy by feature id
  /// d(capture pose)/d(t_d) = [w_I; v_G_I] when the observations arrived (zero without a frame).
  Vec6 d_capture_d_time_offset = Vec6::Zero();

  ImuState imuState() const { return imuStateFromParams(pose, speed_bias); }
};

struct WindowLandmark {
  std::int64_t id = 0;
  WindowKeyframe* host = nullptr;
  /// [alpha, beta, rho]: the bearing [alpha, beta, 1] and inverse depth (1/m)
  /// in the host camera. Only rho is estimated (the bearing is the host's
  /// observation) unless ba.landmark_bearing. Three doubles of the window's
  /// landmark pool (SlidingWindow::landmark_values_), not of this object:
  /// Ceres orders the landmarks it eliminates by address, and the pool's
  /// addresses follow the window's own history, not the heap's.
  double* abr = nullptr;
  int slot = -1;  ///< abr = &landmark_values_[3 * slot]
  double& rho() { return abr[2]; }
  struct Observation {
    WindowKeyframe* keyframe = nullptr;
    std::unique_ptr<ceres::CostFunction> factor;  ///< ReprojectionFactor or BearingReprojectionFactor
  };
  std::vector<Observation> observations;  ///< in the other keyframes
  std::unique_ptr<HostBearingFactor> host_factor;  ///< the host's observation, with ba.landmark_bearing
};

struct SolveReport {
  int iterations = 0;
  double initial_cost = 0.0, final_cost = 0.0;
  int landmarks = 0, reprojections = 0, outliers_removed = 0, relinearized = 0;
  bool converged = false;
};

class SlidingWindow {
 public:
  SlidingWindow(const WindowOptions& options, const ImuPropagator& propagator, const Pose& T_I_O, const Pose& T_I_C);
  ~SlidingWindow();

  /// The first keyframe at t_ns with state x and its covariance P (ImuErr
  /// order), xi with its tangent covariance (5x5 in mode xi, 1x1 in
  /// ordinary-b, ignored in ordinary), and the manifold's prior if enabled.
  void start(TimeNs t_ns, const ImuState& x, const Mat15& P, const Xi& xi, const MatX& P_xi,
             const std::optional<ManifoldPrior>& manifold_prior);
  /// A keyframe at t_ns after the newest: its state predicted by the IMU from
  /// the newest, its factors to it. imu / wheels: the buffers covering the interval.
  void addKeyframe(TimeNs t_ns, const std::vector<ImuSample>& imu, const std::vector<WheelSample>& wheels);
  /// A zero-velocity factor on the newest keyframe (mean gyro reading over the still window).
  void addZeroVelocity(const Vec3& mean_w_m);
  /// Undistorted normalized observations of the newest keyframe, with
  /// d(capture pose)/d(t_d) = [w_I; v_G_I] at its stamp (captureTimeJacobian;
  /// used when t_d is estimated).
  void addObservations(const std::vector<std::pair<std::int64_t, Vec2>>& observations,
                       const Vec6& d_capture_d_time_offset = Vec6::Zero());
  /// Re-preintegrates what drifted from its linearization point, solves, and
  /// removes the outlying observations unless told not to (a solve that may
  /// be redone: the gate can take a factor out, and a slip's solve would
  /// have removed the observations that disagree with it).
  SolveReport solve(bool remove_outliers = true);
  /// Removes the observations reprojecting worse than
  /// ba.max_reprojection_error_px or behind a camera, and the landmarks left
  /// without any; returns how many observations.
  int removeOutliers();
  /// The landmarks' reprojection factors in the window (their host bearings not counted).
  int reprojectionCount() const;
  /// Mahalanobis distance^2 of the newest interval's odometry residual as the
  /// filter's gate sees it before its update (S = R + H P H^T, P without this
  /// measurement), from the solved residual and the window's covariance;
  /// nullopt without an odometry factor. The solved residual alone (against
  /// R) was too small to see a terrain step: the solve had bent the poses
  /// to it.
  std::optional<double> newestOdometryMahalanobis() const;
  /// A terrain change (the filter's xi release, odometry_updater.h): the xi
  /// walk into keyframe size() - 1 - intervals_back gets release_sigma added
  /// in quadrature, so the intervals since can take a new xi. False if there
  /// is no such walk factor.
  bool releaseXiWalk(std::size_t intervals_back, const Vec5& release_sigma);
  /// Takes the newest interval's odometry factor out (a gated slip) and puts
  /// the variables back where the last solve started (a rejected slip moves
  /// nothing, as in the filter).
  void rejectNewestOdometry();
  /// Puts the rejected odometry factors of the newest `intervals` intervals
  /// back (a terrain change after all: the xi walk was released); returns how many.
  int restoreRejectedOdometry(std::size_t intervals);
  /// The wheel-speed white-noise density measured in the stream (filter/wheel_noise_meter.h):
  /// the common-mode compensation of the next odometry factors uses the smaller of it and the configured one.
  void setMeasuredSpeedDensity(double density) { measured_speed_density_ = density; }
  /// Marginalizes the oldest keyframe and the landmarks it hosts into the prior.
  void marginalizeOldest();

  std::size_t size() const { return keyframes_.size(); }
  const WindowKeyframe& newest() const { return *keyframes_.back(); }
  /// The newest keyframe's variables, e.g. to start a solve elsewhere (tests).
  WindowKeyframe& newest() { return *keyframes_.back(); }
  const WindowKeyframe& keyframe(std::size_t i) const { return *keyframes_[i]; }
  Xi xiOf(const WindowKeyframe& kf) const;
  /// Covariance of the newest keyframe's [dtheta; dp] (6x6) and xi (5x5),
  /// and t_d's variance (s^2; 0 when it is not estimated) if var_time_offset is given.
  void newestCovariance(Mat6* P_pose, Mat5* P_xi, double* var_time_offset = nullptr) const;
  /// t_d, s (0 when it is not estimated).
  double cameraTimeOffset() const { return time_offset_[0]; }
  bool estimatesCameraTimeOffset() const { return options_.camera_time_offset.estimate; }
  const LinearPrior* prior() const { return prior_.get(); }
  std::size_t landmarkCount() const { return landmarks_.size(); }
  /// Every residual term of the window (prior included), as the solver sees them.
  std::vector<ResidualTerm> terms() const;

 private:
  ParameterBlock poseBlock(WindowKeyframe& kf) const;
  ParameterBlock speedBiasBlock(WindowKeyframe& kf) const;
  ParameterBlock xiBlock(WindowKeyframe& kf) const;
  ParameterBlock manifoldBlock(WindowKeyframe& kf) const;
  ParameterBlock landmarkBlock(WindowLandmark& lm) const;
  ParameterBlock timeOffsetBlock() const;
  /// The factor of lm's observation xy_target in `target`; with t_d
  /// estimated, between the capture poses (CaptureTimeReprojection).
  std::unique_ptr<ceres::CostFunction> makeReprojection(const WindowLandmark& lm, const WindowKeyframe& target,
                                                        const Vec2& xy_target) const;
  /// The parameter blocks of an observation's factor, in its order.
  std::vector<ParameterBlock> observationBlocks(WindowLandmark& lm, const WindowLandmark::Observation& o) const;
  /// Depth of the landmark in the camera of kf (m; <= 0: behind it).
  double landmarkDepth(const WindowLandmark& lm, const WindowKeyframe& kf) const;
  /// The factors of keyframe k (k > 0) to k - 1 and its own.
  void appendKeyframeTerms(std::size_t k, std::vector<ResidualTerm>& out) const;
  void appendLandmarkTerms(WindowLandmark& lm, std::vector<ResidualTerm>& out) const;
  /// `term`, with first-estimate Jacobians when it touches a block of the prior (ba.prior_fej).
  ResidualTerm withFirstEstimates(ResidualTerm term) const;
  /// to.odometry (and to.odometry_compensation) from the wheels of the interval, at from's xi.
  void makeOdometryFactor(const WindowKeyframe& from, WindowKeyframe& to) const;
  std::unique_ptr<ImuFactor> makeImuFactor(const WindowKeyframe& from, const WindowKeyframe& to) const;
  int relinearize();
  void triangulateTracks();

  WindowOptions options_;
  const ImuPropagator& propagator_;
  Pose T_I_O_, T_I_C_;
  PoseManifold pose_manifold_;
  XiDirectionManifold xi_direction_manifold_;
  std::unique_ptr<ceres::LossFunction> reprojection_loss_, odometry_loss_, xi_walk_loss_;
  double shared_xi_[kXiSize] = {};  ///< the ordinary modes' xi
  double time_offset_[1] = {0.0};   ///< t_d, s (WindowOptions::camera_time_offset)
  double measured_speed_density_ = std::numeric_limits<double>::infinity();
  std::deque<std::unique_ptr<WindowKeyframe>> keyframes_;
  std::unordered_map<std::int64_t, std::unique_ptr<WindowLandmark>> landmarks_;
  /// The landmarks' [alpha, beta, rho], three doubles per slot; a freed slot
  /// is reused last-in first-out. Grows by doubling (re-pointing every
  /// landmark: no Ceres problem or prior keeps a landmark block between calls).
  std::vector<double> landmark_values_;
  std::vector<int> free_landmark_slots_;
  /// Gives lm its slot in the pool (the caller sets its three values).
  void assignLandmarkSlot(WindowLandmark& lm);
  using LandmarkIterator = std::unordered_map<std::int64_t, std::unique_ptr<WindowLandmark>>::iterator;
  /// Erases the landmark, frees its slot, returns the next one.
  LandmarkIterator eraseLandmark(LandmarkIterator it);
  /// Tracks not yet landmarks: the keyframes that saw them, oldest first.
  std::unordered_map<std::int64_t, std::vector<WindowKeyframe*>> tracks_;
  std::unique_ptr<LinearPrior> prior_;
  /// Every variable's values when the last solve started (rejectNewestOdometry).
  std::vector<double> values_before_solve_;
  /// Copies every variable into `values` (save) or back from it.
  void copyValues(std::vector<double>& values, bool save);
  /// The FEJ wrappers of the terms handed out since the last solve,
  /// marginalization or covariance (each of those starts by clearing them).
  mutable std::vector<std::unique_ptr<ceres::CostFunction>> fej_terms_;
};

}  // namespace skidvio::ba
