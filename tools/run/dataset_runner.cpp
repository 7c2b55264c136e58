#include "tools/run/dataset_runner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <type_traits>

#include "frontend/image_loader.h"
#include "core/error.h"
#include "filter/ground_feature.h"
#include "tools/run/sensor_pipeline.h"
#include "tools/run/thread_cpu_clock.h"
#ifdef SKIDVIO_HAVE_CERES
#include "tools/ba/ba_estimator.h"
#endif

namespace skidvio {
namespace {

using Clock = std::chrono::steady_clock;

// One dataset stream, read ahead by one sample into the merge queue.
template <class Reader, class Sample>
struct Stream {
  std::optional<Reader> reader;
  bool ended = false;
  /// Pushes the next sample unless the queue holds one of this stream already.
  void refill(TimeOrderedQueue& queue, SensorStream stream) {
    if (ended || queue.queued(stream) > 0) return;
    Sample next;
    ended = !reader || !reader->next(next);
    if (!ended) queue.push(next);
  }
  ReadStats stats() const { return reader ? reader->stats() : ReadStats(); }
};

CameraFeed feedOf(CameraSource source) {
  return source == CameraSource::kTracks ? CameraFeed::kTracks
         : source == CameraSource::kImages ? CameraFeed::kImages
                                           : CameraFeed::kNone;
}

// The camera stream: tracks.csv frames, or cam0/data.csv entries whose file
// is decoded only if the pipeline asks.
class CameraStream {
 public:
  CameraStream(const Dataset& dataset, CameraSource source) : layout_(dataset.layout()) {
    if (source == CameraSource::kTracks) tracks_.emplace(dataset.openTracks());
    if (source == CameraSource::kImages) images_.emplace(dataset.openImages());
  }
  void refill(TimeOrderedQueue& queue) {
    if (ended_ || queue.queued(SensorStream::kCamera) > 0) return;
    CameraSample sample;
    if (tracks_) {
      FeatureFrame frame;
      ended_ = !tracks_->next(frame);
      sample.t_ns = frame.t_ns;
      sample.tracks = std::move(frame);
    } else if (images_) {
      ImageEntry entry;
      ended_ = !images_->next(entry);
      sample.t_ns = entry.t_ns;
      sample.source = layout_.imagePath(entry).string();
      sample.load_grey = [path = sample.source] { return loadGreyImage(path); };
    } else {
      ended_ = true;
    }
    if (!ended_) queue.push(std::move(sample));
  }
  ReadStats stats() const {
    if (tracks_) return tracks_->stats();
    if (images_) return images_->stats();
    return ReadStats();
  }

 private:
  DatasetLayout layout_;
  std::optional<TracksReader> tracks_;
  std::optional<ImageListReader> images_;
  bool ended_ = false;
};

// The run itself, for the filter (Estimator) or the BA (ba::BaEstimator):
// the streams are sorted files, one sample of each in the queue, the
// earliest processed next (TimeOrderedQueue::popEarliest).
template <class AnyEstimator>
RunSummary runWith(const Dataset& dataset, const RunConfig& config, CameraSource source,
                   const RunCallbacks& callbacks) {
  RunSummary summary;
  summary.camera_used = resolveCameraSource(dataset, source, config);
  const RobotConfig& robot = config.base.robot;
  summary.camera_over_ground_m = cameraOverGround(robot.T_I_O, robot.camera.T_I_C);
  summary.ground_rows = std::is_same_v<AnyEstimator, Estimator> && summary.camera_used != CameraSource::kNone &&
                        groundRowsApply(config.filter.msckf.ground, robot.T_I_O, robot.camera.T_I_C);
  SensorPipelineOf<AnyEstimator> pipeline(config, feedOf(summary.camera_used),
                                          {callbacks.on_keyframe, callbacks.on_imu_pose, {}});
  TimeOrderedQueue queue(queueOptionsFor(config));
  Stream<ImuReader, ImuSample> imu;
  imu.reader.emplace(dataset.openImu());
  Stream<WheelReader, WheelSample> wheels;
  wheels.reader.emplace(dataset.openWheels());
  CameraStream camera(dataset, summary.camera_used);

  const Clock::time_point wall0 = Clock::now();
  const double cpu0 = threadCpuSeconds();
  Clock::time_point last_progress = wall0;
  TimeNs first_t = -1, last_t = 0;
  while (true) {
    imu.refill(queue, SensorStream::kImu);
    wheels.refill(queue, SensorStream::kWheels);
    camera.refill(queue);
    if (queue.empty()) break;
    if (callbacks.should_stop && callbacks.should_stop()) {
      summary.interrupted = true;
      break;
    }
    const SensorSample sample = *queue.popEarliest();
    const TimeNs t = stampOf(sample);
    pipeline.process(sample);
    if (first_t < 0) first_t = t;
    last_t = t;
    if (callbacks.on_progress) {
      const Clock::time_point now = Clock::now();
      if (std::chrono::duration<double>(now - last_progress).count() >= callbacks.progress_interval_s) {
        last_progress = now;
        callbacks.on_progress({t, toSeconds(t - first_t), std::chrono::duration<double>(now - wall0).count(),
                               pipeline.estimator().counters().keyframes});
      }
    }
  }
  pipeline.finish();

  summary.data_duration_s = first_t >= 0 ? toSeconds(last_t - first_t) : 0.0;
  summary.wall_s = std::chrono::duration<double>(Clock::now() - wall0).count();
  summary.cpu_s = threadCpuSeconds() - cpu0;
  summary.estimator_cpu_s = pipeline.estimatorCpuS();
  summary.decode_ms = pipeline.decodeMs();
  summary.tracking_ms = pipeline.trackingMs();
  summary.unreadable_images = pipeline.unreadableImages();
  summary.first_unreadable_image = pipeline.firstUnreadableImage();
  summary.counters = pipeline.estimator().counters();
  summary.events = pipeline.estimator().events();
  if constexpr (std::is_same_v<AnyEstimator, Estimator>) {
    const State* state = pipeline.estimator().state();
    if (state != nullptr && state->hasGroundOffset()) {
      const int i = state->groundOffsetBlock().offset;
      summary.ground_offset_m = state->groundOffset();
      summary.ground_offset_sigma_m = std::sqrt(std::max(0.0, state->covariance()(i, i)));
    }
  }
  summary.imu_stats = imu.stats();
  summary.wheel_stats = wheels.stats();
  summary.camera_stats = camera.stats();
  return summary;
}

}  // namespace

TimeOrderedQueueOptions queueOptionsFor(const RunConfig& config) {
  TimeOrderedQueueOptions o;
  o.wheel_offset_ns = fromSeconds(config.base.robot.wheels.time_offset_s);
  o.camera_offset_ns = fromSeconds(config.base.robot.camera.time_offset_s);
  return o;
}

CameraSource resolveCameraSource(const Dataset& dataset, CameraSource source, const RunConfig& config) {
  if (source == CameraSource::kAuto)
    source = dataset.has(DatasetFile::kTracks)   ? CameraSource::kTracks
             : dataset.has(DatasetFile::kImages) ? CameraSource::kImages
                                                 : CameraSource::kNone;
  return config.filter.use_camera ? source : CameraSource::kNone;
}

RunSummary runDataset(const std::string& dataset_dir, const RunConfig& config, CameraSource source,
                      const RunCallbacks& callbacks) {
  const Dataset dataset(dataset_dir, config.base.dataset.timestamp_policy);
  if (config.estimator == EstimatorKind::kBa) {
#ifdef SKIDVIO_HAVE_CERES
    return runWith<ba::BaEstimator>(dataset, config, source, callbacks);
#else
    throw InputError("estimator", "skidvio was built without the BA: install Ceres (apt-get install libceres-dev) "
                                  "and rebuild (docs/ba.md)");
#endif
  }
  return runWith<Estimator>(dataset, config, source, callbacks);
}

}  // namespace skidvio
