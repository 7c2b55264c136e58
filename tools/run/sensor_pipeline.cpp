#include "tools/run/sensor_pipeline.h"

#include <stdexcept>
#include <utility>

#include "core/error.h"
#include "filter/estimator_config.h"
#include "tools/run/thread_cpu_clock.h"
#ifdef SKIDVIO_HAVE_CERES
#include "tools/ba/ba_estimator.h"
#endif

namespace skidvio {
namespace {

// Each estimator from its config sections, and the gyro bias the frontend's
// rotation-aided KLT uses from it.
template <class AnyEstimator>
struct EstimatorTraits;

template <>
struct EstimatorTraits<Estimator> {
  static Estimator make(const RunConfig& config, const Calibration& calib) { return Estimator(config.filter, calib); }
  static Vec3 gyroBias(const Estimator& e) { return e.state() ? e.state()->imu().b_g : Vec3::Zero(); }
};

#ifdef SKIDVIO_HAVE_CERES
template <>
struct EstimatorTraits<ba::BaEstimator> {
  static ba::BaEstimator make(const RunConfig& config, const Calibration& calib) {
    return ba::BaEstimator(config.filter, config.ba, calib);
  }
  static Vec3 gyroBias(const ba::BaEstimator& e) { return e.gyroBias(); }
};
#endif

// Without a camera feed (none in the dataset, `run --camera none`) the
// estimator runs wheel-inertial from the start. The filter would anyway, as
// no frame ever arrives; the BA has no camera timeout and made no keyframe.
RunConfig forFeed(const RunConfig& config, CameraFeed feed) {
  RunConfig c = config;
  if (feed == CameraFeed::kNone) c.filter.use_camera = false;
  return c;
}

}  // namespace

template <class AnyEstimator>
SensorPipelineOf<AnyEstimator>::SensorPipelineOf(const RunConfig& config, CameraFeed feed, PipelineSinks sinks)
    : feed_(feed),
      sinks_(std::move(sinks)),
      calib_(calibrationFromRobot(config.base.robot)),
      estimator_(EstimatorTraits<AnyEstimator>::make(forFeed(config, feed), calib_)) {
  if (feed_ == CameraFeed::kImages) {
    if (!calib_.camera) throw std::invalid_argument("SensorPipeline: images need the robot config's camera");
    loader_.emplace(config.frontend, calib_.camera->width(), calib_.camera->height());
    const FrontendOptions& f = config.frontend;
    tracker_.emplace(f, calib_.camera,
                     f.mask_path.empty() ? cv::Mat()
                                         : loadMask(f.mask_path, calib_.camera->width(), calib_.camera->height()));
  }
}

template <class AnyEstimator>
void SensorPipelineOf<AnyEstimator>::process(const SensorSample& sample) {
  switch (streamOf(sample)) {
    case SensorStream::kImu: processImu(std::get<ImuSample>(sample)); break;
    case SensorStream::kWheels: estimator_.addWheel(std::get<WheelSample>(sample)); break;
    case SensorStream::kCamera: processFrame(std::get<CameraSample>(sample)); break;
  }
  drain();
}

template <class AnyEstimator>
void SensorPipelineOf<AnyEstimator>::processImu(const ImuSample& sample) {
  estimator_.addImu(sample);
  // The gyro between two tracked images, for the frontend's rotation-aided
  // KLT (bias from the estimator once it has one).
  if (tracker_) gyro_.add(sample, EstimatorTraits<AnyEstimator>::gyroBias(estimator_));
  if (sinks_.on_imu_pose) {
    drain();  // keyframes first: an IMU-rate pose never comes before an earlier keyframe
    if (const std::optional<StampedPose> T_G_O = estimator_.predictedPoseAtLatestImu()) sinks_.on_imu_pose(*T_G_O);
  }
}

template <class AnyEstimator>
void SensorPipelineOf<AnyEstimator>::processFrame(const CameraSample& frame) {
  if (frame.tracks) {
    if (feed_ != CameraFeed::kTracks) throw std::invalid_argument("SensorPipeline: pre-tracked frame without a tracks feed");
    FeatureFrame features = *frame.tracks;
    features.t_ns = frame.t_ns;
    estimator_.addFrame(features);
    return;
  }
  if (feed_ != CameraFeed::kImages || !frame.load_grey)
    throw std::invalid_argument("SensorPipeline: camera image without an image feed");
  if (!estimator_.wantsFrame(frame.t_ns)) {
    estimator_.addFrame(FeatureFrame{frame.t_ns, {}});  // counted, skipped unseen
    return;
  }
  const double t0 = threadCpuSeconds();
  cv::Mat grey;
  try {
    grey = loader_->prepare(frame.load_grey(), frame.source);
  } catch (const InputError& e) {
    // A camera that drops a frame costs that frame: tracking goes on from
    // the last good image at the next one.
    if (unreadable_images_++ == 0) first_unreadable_image_ = e.what();
    estimator_.addFrame(FeatureFrame{frame.t_ns, {}});
    return;
  }
  const double t1 = threadCpuSeconds();
  std::optional<Mat3> R_Ccur_Cprev;
  if (gyro_.started()) R_Ccur_Cprev = cameraRotationFromImu(gyro_.rotationAt(frame.t_ns), calib_.T_I_C.R);
  tracker_->track(frame.t_ns, grey, tracked_, nullptr, R_Ccur_Cprev);
  gyro_.restart(frame.t_ns);
  decode_ms_.add(1e3 * (t1 - t0));
  tracking_ms_.add(1e3 * (threadCpuSeconds() - t1));
  if (sinks_.on_tracked_frame) sinks_.on_tracked_frame(tracked_);
  estimator_.addFrame(tracked_);
}

template <class AnyEstimator>
void SensorPipelineOf<AnyEstimator>::finish() {
  estimator_.finish();
  drain();
}

template <class AnyEstimator>
void SensorPipelineOf<AnyEstimator>::drain() {
  for (const KeyframeEstimate& e : estimator_.takeEstimates()) {
    estimator_cpu_s_ += e.timing.total_ms * 1e-3;
    if (sinks_.on_keyframe) sinks_.on_keyframe(e);
  }
}

template class SensorPipelineOf<Estimator>;
#ifdef SKIDVIO_HAVE_CERES
template class SensorPipelineOf<ba::BaEstimator>;
#endif

}  // namespace skidvio
