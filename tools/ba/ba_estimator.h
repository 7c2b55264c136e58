#pragma once
/// The sliding-window BA estimator (issue 19, docs/ba.md): the paper's
/// estimator beside the filter, fed the same way (addImu, addWheel,
/// addFrame in time order) and producing the same per-keyframe estimates, so
/// `skidvio run --estimator ba` writes the filter's outputs.
///
/// What it shares with the filter (filter/): the initializer, the keyframe
/// policy and still detector (so the same frames are skipped), the IMU
/// integration, the ICR odometry preintegration and residual, the manifold
/// surface, anchor and residual, the triangulation. What is its own
/// (tools/ba/): the factors as Ceres cost functions, the window, the solve and
/// the marginalization.
///
/// Per keyframe: a new keyframe predicted by the IMU from the newest, its
/// factors, its landmarks' observations; one solve of the window (at most
/// ba.max_iterations Levenberg-Marquardt iterations); the oldest keyframe
/// marginalized once the window holds more than ba.window_keyframes; the
/// estimate of the newest keyframe (the causal estimate, as the filter's) with
/// its covariance from the window's information.
///
/// Parked: one keyframe when the robot comes to rest, with a zero-velocity
/// factor (the filter makes a zero-velocity update there instead), then none
/// until it moves or filter.max_still_interval_s passes.
#include <memory>
#include <optional>
#include <vector>

#include "filter/estimator.h"
#include "filter/imu_rate_predictor.h"
#include "filter/path_scale_check.h"
#include "filter/wheel_noise_meter.h"
#include "tools/ba/ba_options.h"

namespace skidvio::ba {

class SlidingWindow;
struct WindowOptions;

/// The window's options from the filter's and the BA's (max_wheel_gap_s: the
/// wheel-sample gap above which an interval has no odometry factor).
WindowOptions windowOptions(const EstimatorOptions& options, const BaOptions& ba, const Calibration& calibration,
                            double max_wheel_gap_s);

class BaEstimator {
 public:
  /// Throws std::invalid_argument on inconsistent options (as Estimator).
  BaEstimator(const EstimatorOptions& options, const BaOptions& ba, const Calibration& calibration);
  ~BaEstimator();

  void addImu(const ImuSample& sample);
  void addWheel(const WheelSample& sample);
  void addFrame(const FeatureFrame& frame);
  bool wantsFrame(TimeNs t_ns) const;
  void finish();

  bool initialized() const { return init_.has_value(); }
  std::vector<KeyframeEstimate> takeEstimates();
  const EstimatorCounters& counters() const { return counters_; }
  const std::vector<HealthEvent>& events() const { return events_; }
  /// The newest keyframe's gyro bias (zero before the first keyframe).
  Vec3 gyroBias() const;
  /// T_G_O at the latest IMU sample: the newest keyframe's state carried
  /// forward by the IMU mean (as Estimator::predictedPoseAtLatestImu).
  std::optional<StampedPose> predictedPoseAtLatestImu();
  /// The window (null before the first keyframe), for tests.
  const SlidingWindow* window() const { return window_.get(); }

 private:
  struct PendingKeyframe {
    TimeNs t_ns = 0;
    std::optional<FeatureFrame> frame;
    KeyframeReason reason = KeyframeReason::kNone;
    bool still = false;
  };

  void tryInitialize();
  bool isStill(TimeNs t_ns) const;
  /// The keyframe decision at t_ns (kNone: skip); *still tells whether the robot is parked.
  KeyframeReason decide(TimeNs t_ns, bool* still) const;
  /// Makes t_ns a pending keyframe if the policy wants it; returns whether it did.
  bool request(TimeNs t_ns, const std::optional<FeatureFrame>& frame);
  void processPending();
  void processKeyframe(const PendingKeyframe& pending);
  void startWindow(TimeNs t_ns);
  /// After a solve: counts the newest odometry interval as an outlier or not,
  /// takes it out (ba.odometry_gate) or releases xi's walk on a terrain
  /// change; true when the window changed (solve again).
  bool gateNewestOdometry(TimeNs t_ns);
  KeyframeEstimate makeEstimate(const PendingKeyframe& pending) const;
  void trimBuffers();
  void event(TimeNs t_ns, const std::string& what);

  EstimatorOptions options_;
  BaOptions ba_;
  Calibration calib_;
  ImuPropagator propagator_;
  std::unique_ptr<SlidingWindow> window_;
  std::optional<InitialState> init_;
  StillDetectorOptions still_;
  double still_window_s_ = 0.5, init_window_s_ = 1.0, max_wheel_gap_s_ = 0.1;
  std::vector<ImuSample> imu_;
  std::vector<WheelSample> wheels_;
  std::optional<PendingKeyframe> pending_;
  TimeNs last_keyframe_ns_ = 0;
  bool last_keyframe_still_ = false;
  TimeNs last_frame_ns_ = -1;
  ImuRatePredictor imu_rate_;
  ChiSquareTable chi2_;
  WheelNoiseMeter wheel_noise_;
  PathScaleCheck path_scale_;  ///< announces a lost scale (docs/health.md "A path the wheels cannot explain")
  std::optional<Vec3> last_estimate_p_G_O_;  ///< the previous keyframe's output position, for path_scale_
  int consecutive_odometry_outliers_ = 0;
  std::vector<KeyframeEstimate> estimates_;
  EstimatorCounters counters_;
  std::vector<HealthEvent> events_;
};

}  // namespace skidvio::ba
