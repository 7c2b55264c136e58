#pragma once
/// The estimator: the composition of the filter's pieces (DESIGN.md sections
/// 4-9). It only decides what runs when; each measurement lives in its own
/// updater. Feed samples in time order (addImu, addWheel, addFrame); take the
/// per-keyframe estimates with takeEstimates().
///
/// Per keyframe (a camera frame the keyframe policy accepts, or in
/// wheel-inertial mode a wheel sample): IMU propagation to the frame time,
/// clone augmentation, odometry update between the last two clones, one
/// MSCKF update with the tracks that ended or span the window,
/// marginalization of the oldest clone. Frames in between are not processed
/// at all; a robot standing still gets zero-velocity updates and no clones.
///
/// Faults degrade, never kill: non-finite or out-of-order samples are
/// dropped and counted, wheel-sample gaps skip the odometry update, an IMU
/// gap makes no keyframe inside it and is propagated through with inflated
/// process noise (docs/filter_state.md "IMU gaps"), a camera
/// blackout falls back to wheel-inertial keyframes, an unhealthy covariance
/// is reset around the current mean; every such event is counted and
/// recorded (the first ones with their time) for the report.
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/camera_model.h"
#include "core/sample_spacing.h"
#include "filter/divergence_monitor.h"
#include "filter/estimator_options.h"
#include "filter/feature_database.h"
#include "filter/imu_rate_predictor.h"
#include "filter/initializer.h"
#include "filter/state.h"
#include "filter/wheel_noise_meter.h"
#include "filter/xi_observability.h"

namespace skidvio {

/// Fixed calibration of the sensor rig.
struct Calibration {
  Pose T_I_O;                                  ///< odometer frame in the IMU frame
  Pose T_I_C;                                  ///< camera frame in the IMU frame
  std::shared_ptr<const CameraModel> camera;   ///< may be null when use_camera is false
};

/// Cost of one keyframe by stage, milliseconds of wall time.
struct KeyframeTiming {
  double propagation_ms = 0.0;
  double odometry_ms = 0.0;
  double msckf_ms = 0.0;
  double manifold_ms = 0.0;
  double total_ms = 0.0;
};

/// The estimate at one keyframe.
struct KeyframeEstimate {
  TimeNs t_ns = 0;
  Pose T_G_O;                ///< robot base pose
  Mat6 P_O = Mat6::Zero();   ///< covariance of [dtheta_O; dp_G_O] (right perturbation of R_G_O)
  Vec3 v_G_I = Vec3::Zero();
  Vec3 b_g = Vec3::Zero();
  Vec3 b_a = Vec3::Zero();
  Xi xi = Xi::Zero();
  Xi xi_sigma = Xi::Zero();
  bool xi_degenerate = true;         ///< recent motion does not identify xi (paper lemma)
  double xi_observability = 0.0;     ///< excitation of the least excited xi direction (xi_observability.h)
  KeyframeReason reason = KeyframeReason::kNone;
  bool from_camera = true;           ///< false in wheel-inertial mode
  int num_clones = 0;
  /// The camera time offset t_d beyond camera.time_offset_s and its sigma, s
  /// (both 0 when it is not estimated).
  double camera_time_offset_s = 0.0, camera_time_offset_sigma_s = 0.0;
  MsckfStats msckf;
  OdometryUpdateStats odometry;
  ManifoldUpdateStats manifold;
  KeyframeTiming timing;
};

/// The filter's prediction at the latest IMU sample
/// (Estimator::predictedAtLatestImu): mean and pose covariance between updates.
struct ImuRatePrediction {
  TimeNs t_ns = 0;
  ImuState x;                  ///< IMU mean
  Pose T_G_O;                  ///< robot base pose, as KeyframeEstimate::T_G_O
  Mat6 P_O = Mat6::Zero();     ///< covariance of [dtheta_O; dp_G_O], as KeyframeEstimate::P_O
  Mat15 P_imu = Mat15::Zero(); ///< the IMU block (ImuErr order) it comes from
};

/// Counts of everything that did not go as planned, and of the work done.
struct EstimatorCounters {
  long imu_samples = 0, wheel_samples = 0, frames = 0;
  long imu_dropped = 0, wheel_dropped = 0, frames_dropped = 0;  ///< non-finite or not after the previous
  long frames_skipped = 0;       ///< not keyframes: never processed
  long keyframes_deferred = 0;   ///< keyframe requests replaced by a later frame while the IMU was silent
  long keyframes = 0, wheel_keyframes = 0;
  long zero_velocity_updates = 0;
  long odometry_applied = 0, odometry_gated_out = 0, odometry_gaps = 0;
  long manifold_applied = 0, manifold_gated_out = 0, manifold_reanchors = 0;
  long xi_releases = 0;          ///< terrain changes: xi's covariance re-inflated
  long msckf_features_used = 0, msckf_gated_out = 0, msckf_triangulation_failed = 0;
  long msckf_ground_rows = 0, msckf_ground_rejected = 0;  ///< features with a ground row, rows the gate refused
  long msckf_low_parallax = 0;   ///< features used as low-parallax tracks (msckf.low_parallax_depth_m)
  long undistort_failed = 0;
  long camera_blackouts = 0;     ///< times the camera went silent longer than camera_timeout_s
  long frozen_frames = 0;        ///< keyframe frames identical to the previous keyframe's while moving, used without features
  long imu_gaps = 0;             ///< IMU data gaps longer than the gap limit (from the data), each counted once
  long update_failures = 0, covariance_resets = 0;
  long imu_out_of_range = 0, wheel_out_of_range = 0;  ///< readings beyond SampleRangeOptions, dropped
  long gyro_spikes = 0;  ///< one-sample gyro spikes interpolated away (SampleRangeOptions::max_gyro_spike_rad_s)
  long xi_resets = 0;  ///< xi left the ICR model's valid region and was put back to its prior
  long estimate_jumps = 0;  ///< keyframes whose estimate moved far more than the wheels (divergence_monitor.h)
  long rejection_streaks = 0;  ///< runs of DivergenceOptions::rejection_streak rejected wheel intervals (reported)
  long camera_time_offset_resets = 0;  ///< t_d beyond CameraTimeOffsetOptions::max_abs_s, put back to 0
  long divergence_recoveries = 0;  ///< velocity re-initialized from the wheels (divergence_monitor.h)
};

/// A fault and when it happened.
struct HealthEvent {
  TimeNs t_ns = 0;
  std::string what;
};

class Estimator {
 public:
  /// Throws std::invalid_argument on inconsistent options (e.g. the camera
  /// enabled without a camera model, an unusable xi prior).
  Estimator(const EstimatorOptions& options, const Calibration& calibration);

  void addImu(const ImuSample& sample);
  void addWheel(const WheelSample& sample);
  /// A camera frame of distorted pixel tracks. Only keyframes are processed.
  void addFrame(const FeatureFrame& frame);
  /// Whether a frame at t_ns would be a keyframe now, so a caller can skip
  /// decoding an image that would be thrown away.
  bool wantsFrame(TimeNs t_ns) const;
  /// Processes what is still pending at the end of the data.
  void finish();

  bool initialized() const { return state_ != nullptr; }
  /// Estimates of the keyframes processed since the last call.
  std::vector<KeyframeEstimate> takeEstimates();
  /// The same into `out` (cleared first): its storage becomes the next
  /// estimates' storage, so a caller that keeps `out` allocates nothing.
  void takeEstimates(std::vector<KeyframeEstimate>& out);
  const EstimatorCounters& counters() const { return counters_; }
  /// The first kMaxEvents events (later ones are only counted).
  const std::vector<HealthEvent>& events() const { return events_; }
  static constexpr std::size_t kMaxEvents = 200;
  /// Null before initialization.
  const State* state() const { return state_.get(); }
  /// Median sample spacings measured so far (s; the configured rates' before a few samples).
  double imuSpacingS() const { return imu_spacing_.spacingS(); }
  double wheelSpacingS() const { return wheel_spacing_.spacingS(); }
  /// T_G_O at the latest accepted IMU sample (stamped with its time; the
  /// state time if that is later): the filter's mean of the last update
  /// carried forward through the IMU samples since, mean only, without any
  /// update (ImuRatePredictor), converted as the keyframe estimates are.
  /// nullopt before initialization. Not const: it advances the predictor's
  /// cache, a few IMU steps per call; costs nothing unless called.
  std::optional<StampedPose> predictedPoseAtLatestImu();
  /// The same prediction with the IMU mean and the covariance of the last
  /// update propagated alongside (ImuRatePredictor::covariance, 15x15 per
  /// IMU step); the mean and pose equal predictedPoseAtLatestImu's.
  std::optional<ImuRatePrediction> predictedAtLatestImu();
  /// The propagator of the IMU-rate prediction, for callers that carry it
  /// further through samples not yet added (the ROS node's look-ahead).
  const ImuPropagator& propagator() const { return propagator_; }
  /// Covariance of [dtheta_O; dp_G_O] from the IMU pose block of x (T_G_O = T_G_I T_I_O).
  Mat6 odometerPoseCovariance(const ImuState& x, const Mat6& P_pose_I) const;

 private:
  struct PendingKeyframe {
    TimeNs t_ns = 0;
    std::optional<FeatureFrame> frame;
    KeyframeReason reason = KeyframeReason::kNone;
    bool zupt = false;  ///< a zero-velocity update instead of a keyframe
  };

  void tryInitialize();
  /// Interpolates away a one-sample spike of the newest buffered gyro sample,
  /// given the sample after it (SampleRangeOptions::max_gyro_spike_rad_s).
  void repairGyroSpike(const ImuSample& next);
  /// Whether `frame` repeats the last keyframe's features exactly (a frozen
  /// camera); counts and reports it.
  bool frozenLike(const FeatureFrame& frame);
  StateInit makeStateInit(const InitialState& init);
  /// still: isStill(t_ns), computed once by the caller.
  MotionSinceKeyframe motionSinceKeyframe(TimeNs t_ns, bool still) const;
  bool isStill(TimeNs t_ns) const;
  /// The samples of the still test's window ending at t_ns, into still_imu_ and still_wheels_.
  void stillWindow(TimeNs t_ns) const;
  /// A pending keyframe (or ZUPT) with a copy of `frame` in recycled storage.
  PendingKeyframe makePending(TimeNs t_ns, const FeatureFrame* frame, KeyframeReason reason, bool zupt);
  /// Processes and clears pending_, then keeps its features' storage.
  void processPendingNow();
  /// The latest IMU sample is older than t_ns by more than the IMU gap limit.
  bool imuSilentAt(TimeNs t_ns) const;
  /// A frame while the IMU is silent and a keyframe is pending: it replaces
  /// the pending request if it is a keyframe itself, so the one keyframe
  /// made across the gap comes as late in it as possible.
  void deferForImuGap(const FeatureFrame& frame);
  /// Where a camera keyframe of a frame stamped t_ns (IMU clock, the config's
  /// offset applied) is cloned: t_ns + t_d, t_d held within max_abs_s.
  TimeNs captureKey(TimeNs frame_t_ns) const;
  /// The clone's d(capture pose)/d(t_d) at the state's time (camera_time_offset.h).
  Vec6 captureJacobianNow() const;
  /// t_d beyond max_abs_s: back to 0 with the prior's variance, an event.
  void checkCameraTimeOffset(TimeNs t_ns);
  KeyframeReason decide(TimeNs t_ns, bool still) const;
  void processPending();
  void processKeyframe(const PendingKeyframe& pending);
  void processStill(TimeNs t_ns);
  void propagateTo(TimeNs t_ns);
  void checkHealthAndRecover(TimeNs t_ns);
  /// The divergence monitor's verdict on this keyframe and, when it fires,
  /// the repair: velocity from the wheels, attitude, bias and xi covariances
  /// widened to their initial sigmas, an event.
  void checkDivergence(TimeNs t_ns, const OdometryUpdateStats& odometry);
  /// The covariances a divergence recovery widens: attitude, IMU biases, xi.
  void widenAfterDivergence();
  /// Before a still update: a recovery when the filter moves faster than the
  /// speed sign allows and the update's NIS is beyond zupt.gate_probability's
  /// quantile, while IMU and wheels are still. Whether it recovered.
  bool recoverStillDivergence(TimeNs t_ns, const Vec3& mean_w_m);
  /// Mean ICR velocity of O (vx, vy, yaw rate, in O) over the wheel samples
  /// of the last `window_s` before t_ns; nullopt without samples there.
  std::optional<PlanarVelocity> wheelVelocity(TimeNs t_ns, double window_s) const;
  void trimBuffers();
  /// Limits from the measured sample spacing (SamplingLimitOptions); t_ns
  /// stamps the report of a rate that disagrees with the config.
  void updateSamplingLimits(TimeNs t_ns);
  void reportRateMismatch(TimeNs t_ns, const char* stream, const SampleSpacing& spacing, bool& reported);
  /// Keeps the event while fewer than kMaxEvents are kept. Its text goes into
  /// a string of event_text_pool_ (reserved at construction), so an event
  /// costs no allocation unless its text is longer than kEventTextCapacity.
  void event(TimeNs t_ns, std::string_view what);
  KeyframeEstimate makeEstimate(const PendingKeyframe& pending) const;
  /// T_G_O = T_G_I T_I_O of an IMU state (DESIGN.md section 6).
  Pose odometerPose(const ImuState& x) const { return x.pose() * calib_.T_I_O; }

  EstimatorOptions options_;
  Calibration calib_;
  ImuPropagator propagator_;
  ImuPropagator propagator_xi_held_;
  OdometryUpdater odometry_;
  WheelNoiseMeter wheel_noise_;
  bool gravity_refusal_reported_ = false;  ///< "no gravity" said once (tryInitialize)  ///< white speed noise in the stream, for the odometry update
  ManifoldUpdater manifold_;
  std::unique_ptr<MsckfUpdater> msckf_;
  FeatureDatabase features_;
  std::vector<const FeatureTrack*> msckf_tracks_;  ///< of one keyframe, into features_; capacity kept
  XiObservabilityWindow xi_observability_;
  DivergenceMonitor divergence_;
  std::optional<Vec3> last_estimate_p_G_O_;  ///< O's position at the previous keyframe estimate
  ImuRatePredictor imu_rate_;  ///< only used by predictedPoseAtLatestImu

  SampleSpacing imu_spacing_, wheel_spacing_;
  bool imu_rate_reported_ = false, wheel_rate_reported_ = false;
  // The limits in force (updateSamplingLimits).
  double imu_gap_limit_s_ = 0.0;
  double zupt_gate_nis_ = 0.0;  ///< chi-square quantile of zupt.gate_probability, 6 dof
  double still_window_s_ = 0.0;
  double init_window_s_ = 0.0;
  StillDetectorOptions still_;

  std::unique_ptr<State> state_;
  StateInit initial_;  ///< kept for covariance resets
  std::vector<ImuSample> imu_;
  std::vector<WheelSample> wheels_;
  std::optional<PendingKeyframe> pending_;
  TimeNs last_keyframe_ns_ = 0;
  /// The features of the last keyframe frame, to see a camera that repeats
  /// its last image (a frozen driver); capacity kept, so no allocation.
  std::vector<FeatureObservation> last_keyframe_features_;
  bool camera_frozen_ = false;
  TimeNs last_frame_ns_ = -1;
  TimeNs last_still_update_ns_ = 0;
  TimeNs imu_gap_seen_ns_ = -1;    ///< start of the last IMU gap counted
  TimeNs imu_gap_closed_ns_ = -1;  ///< start of the last IMU gap reported as bridged
  bool imu_gap_since_clone_ = false;  ///< the propagation since the newest clone crossed an IMU gap
  bool camera_silent_ = false;
  bool xi_degenerate_ = true;
  double xi_observability_value_ = 0.0;

  std::vector<KeyframeEstimate> estimates_;
  /// The features of the last processed keyframe's frame, whose storage the
  /// next pending keyframe reuses (no allocation per keyframe).
  std::vector<FeatureObservation> spare_features_;
  /// Windows of isStill and processStill, kept (no allocation per call).
  mutable std::vector<ImuSample> still_imu_;
  mutable std::vector<WheelSample> still_wheels_;
  EstimatorCounters counters_;
  std::vector<HealthEvent> events_;
  static constexpr std::size_t kEventTextCapacity = 160;
  static constexpr std::size_t kReservedSamples = 4096;
  std::vector<std::string> event_text_pool_;
};

}  // namespace skidvio
