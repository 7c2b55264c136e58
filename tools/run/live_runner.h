#pragma once
/// The estimator on samples that arrive while the robot drives (the ROS
/// node, docs/ros.md), on the code path of `skidvio run`: samples go into a
/// TimeOrderedQueue with a latency window, and each one the window releases
/// goes through the same SensorPipeline, so the keyframe estimates are those
/// of `run` on the same samples whenever no sample arrives later than the
/// window.
///
/// The pose at IMU rate does not wait for the window: predictNewest()
/// carries the filter's IMU-rate prediction (Estimator::predictedAtLatestImu)
/// on through the IMU samples still in the queue, so a pose is ready as soon
/// as its IMU sample arrives. No ROS types here.
#include <optional>

#include "tools/run/sensor_pipeline.h"
#include "tools/run/time_ordered_queue.h"

namespace skidvio {

struct LiveOptions {
  /// Latency window, s of data time: a sample is processed once a sample
  /// stamped this much later has arrived (TimeOrderedQueue::window_ns). A
  /// negative time offset of the wheels or the camera (their stamps moved
  /// back onto the IMU's clock) is added to it: those samples arrive that
  /// much later than the IMU samples of the same time.
  double window_s = 0.1;
  std::size_t max_queued_samples = 20000;  ///< bound of the queue (all streams)
  std::size_t max_queued_frames = 30;      ///< bound on camera frames in it (images)
};

class LiveRunner {
 public:
  /// std::invalid_argument for unusable options (negative window, zero bounds)
  /// or an inconsistent config (SensorPipeline).
  LiveRunner(const RunConfig& config, CameraFeed feed, const LiveOptions& options, PipelineSinks sinks);

  /// Adds one sample (stamp on its sensor's clock: the config's time offsets
  /// are applied here) and processes every sample the window releases.
  /// InputError from an image that cannot be loaded propagates after the
  /// queue is consistent; the frame is then lost (the estimator sees the
  /// camera go silent if it persists).
  PushOutcome add(SensorSample sample);
  /// Processes everything queued, whatever the window (no data for a while).
  void flush();
  /// End of data: flush and the estimator's pending keyframe.
  void finish();

  /// The pose at the newest IMU sample received: the prediction at the last
  /// processed IMU sample carried through the queued ones (mean and the IMU
  /// block of the covariance, ImuPropagator::propagateImu). nullopt before
  /// the estimator is initialized.
  std::optional<ImuRatePrediction> predictNewest();
  /// The prediction at the last processed IMU sample (Estimator::
  /// predictedAtLatestImu): in time order, as `run --imu-rate` gives it.
  std::optional<ImuRatePrediction> predictLatestProcessed() {
    return pipeline_.estimator().predictedAtLatestImu();
  }
  /// The IMU sample processed last (its gyro reading, for a twist).
  const std::optional<ImuSample>& lastProcessedImu() const { return last_processed_imu_; }

  const TimeOrderedQueue& queue() const { return queue_; }
  /// The window in force (window_s and the offsets), s.
  double windowS() const { return toSeconds(queue_.options().window_ns); }
  const SensorPipeline& pipeline() const { return pipeline_; }

 private:
  void processReady(bool all);

  SensorPipeline pipeline_;
  TimeOrderedQueue queue_;
  std::optional<ImuSample> last_processed_imu_;
};

}  // namespace skidvio
