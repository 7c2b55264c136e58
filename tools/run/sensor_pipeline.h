#pragma once
/// What happens to each sample once it is next in time order, for the
/// offline run and the ROS node alike (one code path, docs/ros.md): the
/// IMU, wheel and camera samples go into one estimator (the filter, or the
/// BA of tools/ba: both take samples in time order and hand out keyframe
/// estimates); a camera image is decoded and tracked by the frontend only
/// when the estimator wants the frame (Estimator::wantsFrame), with the gyro's rotation since the last
/// tracked image as the KLT prior; every keyframe estimate, and on request
/// the pose predicted at every IMU sample, goes to the sinks.
#include <functional>
#include <optional>

#include "filter/estimator.h"
#include "frontend/feature_tracker.h"
#include "frontend/gyro_rotation_integrator.h"
#include "frontend/image_loader.h"
#include "tools/run/latency_histogram.h"
#include "tools/run/run_config.h"
#include "tools/run/sensor_sample.h"

namespace skidvio {

/// How camera frames reach the pipeline.
enum class CameraFeed {
  kNone,    ///< wheel-inertial: no camera samples
  kTracks,  ///< pre-tracked features (CameraSample::tracks)
  kImages,  ///< images through the frontend (CameraSample::load_grey)
};

struct PipelineSinks {
  std::function<void(const KeyframeEstimate&)> on_keyframe;
  /// When set: after every IMU sample (and the keyframes it completed, which
  /// go to on_keyframe first) the pose T_G_O predicted at it
  /// (Estimator::predictedPoseAtLatestImu). Unset, nothing is predicted.
  std::function<void(const StampedPose&)> on_imu_pose;
  /// When set: every frame the frontend tracked, as the estimator gets it.
  std::function<void(const FeatureFrame&)> on_tracked_frame;
};

/// Instantiated for Estimator (SensorPipeline, the one the node uses) and,
/// when the BA is built, ba::BaEstimator (sensor_pipeline.cpp).
template <class AnyEstimator>
class SensorPipelineOf {
 public:
  /// Builds the estimator from the config (std::invalid_argument on
  /// inconsistent options, as Estimator) and, for kImages, the frontend.
  SensorPipelineOf(const RunConfig& config, CameraFeed feed, PipelineSinks sinks);

  /// One sample, in time order (TimeOrderedQueue). A camera sample of the
  /// wrong kind for the feed (an image with kTracks, anything with kNone) is
  /// std::invalid_argument. An image that cannot be loaded (missing, corrupt,
  /// wrong size) costs that frame only: the estimator gets it without
  /// features, as a frame the camera dropped, and it is counted.
  void process(const SensorSample& sample);
  /// At the end of the data: what is still pending.
  void finish();

  const AnyEstimator& estimator() const { return estimator_; }
  /// For the node's IMU-rate prediction (Estimator::predictedAtLatestImu).
  AnyEstimator& estimator() { return estimator_; }
  CameraFeed feed() const { return feed_; }
  const Calibration& calibration() const { return calib_; }

  double estimatorCpuS() const { return estimator_cpu_s_; }  ///< sum of the keyframe stage timings (s)
  const LatencyHistogram& decodeMs() const { return decode_ms_; }      ///< per decoded image (thread CPU, ms)
  const LatencyHistogram& trackingMs() const { return tracking_ms_; }  ///< per decoded image: track() (thread CPU, ms)
  long unreadableImages() const { return unreadable_images_; }
  /// The first unreadable image's error (file and problem); empty if none.
  const std::string& firstUnreadableImage() const { return first_unreadable_image_; }

 private:
  void processImu(const ImuSample& sample);
  void processFrame(const CameraSample& frame);
  void drain();

  CameraFeed feed_;
  PipelineSinks sinks_;
  Calibration calib_;
  AnyEstimator estimator_;
  std::optional<ImageLoader> loader_;
  std::optional<FeatureTracker> tracker_;
  FeatureFrame tracked_;  ///< the tracker's output, kept so that its storage is reused
  GyroRotationIntegrator gyro_;
  double estimator_cpu_s_ = 0.0;
  LatencyHistogram decode_ms_, tracking_ms_;
  long unreadable_images_ = 0;
  std::string first_unreadable_image_;
};

using SensorPipeline = SensorPipelineOf<Estimator>;

}  // namespace skidvio
