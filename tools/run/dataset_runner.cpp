#include "tools/run/dataset_runner.h"

#include <chrono>
#include <optional>

#include "frontend/feature_tracker.h"
#include "frontend/gyro_rotation_integrator.h"
#include "frontend/image_loader.h"
#include "core/error.h"
#include "tools/run/thread_cpu_clock.h"
#ifdef SKIDVIO_HAVE_CERES
#include "tools/ba/ba_estimator.h"
#endif

namespace skidvio {
namespace {

// The gyro bias the frontend's rotation-aided KLT uses, from either estimator.
Vec3 gyroBiasOf(const Estimator& estimator) {
  return estimator.state() ? estimator.state()->imu().b_g : Vec3::Zero();
}
#ifdef SKIDVIO_HAVE_CERES
Vec3 gyroBiasOf(const ba::BaEstimator& estimator) { return estimator.gyroBias(); }
#endif

using Clock = std::chrono::steady_clock;

// One stream of samples with a look-ahead of one, so streams can be merged by
// time; offset_ns puts its stamps on the IMU's clock (wheels.time_offset_s).
template <class Reader, class Sample>
struct Stream {
  std::optional<Reader> reader;
  Sample next;
  bool has_next = false;
  TimeNs offset_ns = 0;
  void advance() {
    has_next = reader && reader->next(next);
    if (has_next) next.t_ns += offset_ns;
  }
  TimeNs t() const { return has_next ? next.t_ns : std::numeric_limits<TimeNs>::max(); }
};

// The camera: either tracks.csv frames or image entries that are decoded and
// tracked on demand.
class CameraInput {
 public:
  CameraInput(const Dataset& dataset, CameraSource source, const RunConfig& config, const Calibration& calib) {
    if (source == CameraSource::kAuto)
      source = dataset.has(DatasetFile::kTracks)   ? CameraSource::kTracks
               : dataset.has(DatasetFile::kImages) ? CameraSource::kImages
                                                   : CameraSource::kNone;
    if (!config.filter.use_camera) source = CameraSource::kNone;
    used_ = source;
    offset_ns_ = fromSeconds(config.base.robot.camera.time_offset_s);
    if (source == CameraSource::kTracks) {
      tracks_.emplace(dataset.openTracks());
      advance();
    } else if (source == CameraSource::kImages) {
      images_.emplace(dataset.openImages());
      layout_ = dataset.layout();
      loader_.emplace(config.frontend, calib.camera->width(), calib.camera->height());
      tracker_.emplace(config.frontend, calib.camera);
      R_I_C_ = calib.T_I_C.R;
      advance();
    }
  }
  CameraSource used() const { return used_; }
  TimeNs t() const { return has_next_ ? t_next_ : std::numeric_limits<TimeNs>::max(); }

  /// The gyro between two tracked images, for the frontend's rotation-aided
  /// KLT (bias from the estimator once it has one).
  template <class AnyEstimator>
  void addImu(const ImuSample& sample, const AnyEstimator& estimator) {
    if (!images_) return;
    gyro_.add(sample, gyroBiasOf(estimator));
  }

  /// Feeds the next frame to the estimator (decoding only wanted images).
  template <class AnyEstimator>
  void feed(AnyEstimator& estimator, RunSummary& summary) {
    if (tracks_) {
      estimator.addFrame(frame_);
    } else if (images_) {
      if (estimator.wantsFrame(image_.t_ns)) {
        const double t0 = threadCpuSeconds();
        const cv::Mat grey = loader_->load(layout_.imagePath(image_).string());
        const double t1 = threadCpuSeconds();
        std::optional<Mat3> R_Ccur_Cprev;
        if (gyro_.started()) R_Ccur_Cprev = cameraRotationFromImu(gyro_.rotationAt(image_.t_ns), R_I_C_);
        const FeatureFrame frame = tracker_->track(image_.t_ns, grey, nullptr, R_Ccur_Cprev);
        gyro_.restart(image_.t_ns);
        summary.decode_ms.add(1e3 * (t1 - t0));
        summary.tracking_ms.add(1e3 * (threadCpuSeconds() - t1));
        estimator.addFrame(frame);
      } else {
        estimator.addFrame(FeatureFrame{image_.t_ns, {}});  // counted, skipped unseen
      }
    }
    advance();
  }
  ReadStats stats() const {
    if (tracks_) return tracks_->stats();
    if (images_) return images_->stats();
    return ReadStats();
  }

 private:
  // Frame stamps on the IMU's clock (camera.time_offset_s).
  void advance() {
    if (tracks_) {
      has_next_ = tracks_->next(frame_);
      frame_.t_ns += offset_ns_;
      t_next_ = frame_.t_ns;
    } else if (images_) {
      has_next_ = images_->next(image_);
      image_.t_ns += offset_ns_;
      t_next_ = image_.t_ns;
    }
  }

  CameraSource used_ = CameraSource::kNone;
  std::optional<TracksReader> tracks_;
  std::optional<ImageListReader> images_;
  DatasetLayout layout_{""};
  std::optional<ImageLoader> loader_;
  std::optional<FeatureTracker> tracker_;
  GyroRotationIntegrator gyro_;
  Mat3 R_I_C_ = Mat3::Identity();
  FeatureFrame frame_;
  ImageEntry image_;
  bool has_next_ = false;
  TimeNs t_next_ = 0;
  TimeNs offset_ns_ = 0;
};

// The run itself, for the filter (Estimator) or the BA (ba::BaEstimator):
// both take the samples in time order and hand out keyframe estimates.
template <class AnyEstimator>
RunSummary runWith(AnyEstimator& estimator, const Dataset& dataset, const Calibration& calib, const RunConfig& config,
                   CameraSource source, const RunCallbacks& callbacks) {
  Stream<ImuReader, ImuSample> imu;
  imu.reader.emplace(dataset.openImu());
  imu.advance();
  Stream<WheelReader, WheelSample> wheels;
  wheels.offset_ns = fromSeconds(config.base.robot.wheels.time_offset_s);
  wheels.reader.emplace(dataset.openWheels());
  wheels.advance();
  CameraInput camera(dataset, source, config, calib);

  RunSummary summary;
  summary.camera_used = camera.used();
  const Clock::time_point wall0 = Clock::now();
  const double cpu0 = threadCpuSeconds();
  Clock::time_point last_progress = wall0;
  TimeNs first_t = -1, last_t = 0;

  auto drain = [&] {
    for (const KeyframeEstimate& e : estimator.takeEstimates()) {
      summary.estimator_cpu_s += e.timing.total_ms * 1e-3;
      if (callbacks.on_keyframe) callbacks.on_keyframe(e);
    }
  };
  while (imu.has_next || wheels.has_next || camera.t() != std::numeric_limits<TimeNs>::max()) {
    if (callbacks.should_stop && callbacks.should_stop()) {
      summary.interrupted = true;
      break;
    }
    // Merge by time; at equal stamps IMU first, then wheels, then the camera,
    // so a frame finds the motion data up to its own time.
    const TimeNs t = std::min({imu.t(), wheels.t(), camera.t()});
    if (imu.t() == t) {
      estimator.addImu(imu.next);
      camera.addImu(imu.next, estimator);
      imu.advance();
      if (callbacks.on_imu_pose) {
        drain();  // keyframes first: an IMU-rate pose never comes before an earlier keyframe
        if (const std::optional<StampedPose> T_G_O = estimator.predictedPoseAtLatestImu())
          callbacks.on_imu_pose(*T_G_O);
      }
    } else if (wheels.t() == t) {
      estimator.addWheel(wheels.next);
      wheels.advance();
    } else {
      camera.feed(estimator, summary);
    }
    if (first_t < 0) first_t = t;
    last_t = t;
    drain();
    if (callbacks.on_progress) {
      const Clock::time_point now = Clock::now();
      if (std::chrono::duration<double>(now - last_progress).count() >= callbacks.progress_interval_s) {
        last_progress = now;
        callbacks.on_progress({t, toSeconds(t - first_t), std::chrono::duration<double>(now - wall0).count(),
                               estimator.counters().keyframes});
      }
    }
  }
  estimator.finish();
  drain();

  summary.data_duration_s = first_t >= 0 ? toSeconds(last_t - first_t) : 0.0;
  summary.wall_s = std::chrono::duration<double>(Clock::now() - wall0).count();
  summary.cpu_s = threadCpuSeconds() - cpu0;
  summary.counters = estimator.counters();
  summary.events = estimator.events();
  summary.imu_stats = imu.reader->stats();
  summary.wheel_stats = wheels.reader->stats();
  summary.camera_stats = camera.stats();
  return summary;
}

}  // namespace

RunSummary runDataset(const std::string& dataset_dir, const RunConfig& config, CameraSource source,
                      const RunCallbacks& callbacks) {
  const Dataset dataset(dataset_dir, config.base.dataset.timestamp_policy);
  const Calibration calib = calibrationFromRobot(config.base.robot);
  if (config.estimator == EstimatorKind::kBa) {
#ifdef SKIDVIO_HAVE_CERES
    ba::BaEstimator estimator(config.filter, config.ba, calib);
    return runWith(estimator, dataset, calib, config, source, callbacks);
#else
    throw InputError("estimator", "skidvio was built without the BA: install Ceres (apt-get install libceres-dev) "
                                  "and rebuild (docs/ba.md)");
#endif
  }
  Estimator estimator(config.filter, calib);
  return runWith(estimator, dataset, calib, config, source, callbacks);
}

}  // namespace skidvio
