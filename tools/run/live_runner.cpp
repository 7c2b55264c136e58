#include "tools/run/live_runner.h"

#include <algorithm>
#include <stdexcept>
#include <utility>
#include <vector>

#include "tools/run/dataset_runner.h"

namespace skidvio {
namespace {

TimeOrderedQueueOptions queueOptions(const RunConfig& config, const LiveOptions& live) {
  if (!(live.window_s >= 0.0)) throw std::invalid_argument("LiveRunner: the window must not be negative");
  TimeOrderedQueueOptions o = queueOptionsFor(config);
  // A stream whose stamps are moved back onto the IMU's clock arrives that
  // much later than the IMU samples of the same time: wait for it too.
  o.window_ns = fromSeconds(live.window_s) + std::max({TimeNs{0}, -o.wheel_offset_ns, -o.camera_offset_ns});
  o.max_samples = live.max_queued_samples;
  o.max_frames = live.max_queued_frames;
  return o;
}

}  // namespace

LiveRunner::LiveRunner(const RunConfig& config, CameraFeed feed, const LiveOptions& options, PipelineSinks sinks)
    : pipeline_(config, feed, std::move(sinks)), queue_(queueOptions(config, options)) {}

PushOutcome LiveRunner::add(SensorSample sample) {
  const PushOutcome outcome = queue_.push(std::move(sample));
  processReady(false);
  return outcome;
}

void LiveRunner::flush() { processReady(true); }

void LiveRunner::finish() {
  flush();
  pipeline_.finish();
}

void LiveRunner::processReady(bool all) {
  while (std::optional<SensorSample> s = all ? queue_.popEarliest() : queue_.popReady()) {
    if (streamOf(*s) == SensorStream::kImu) last_processed_imu_ = std::get<ImuSample>(*s);
    pipeline_.process(*s);  // an InputError leaves the queue as it is: the sample is simply gone
  }
}

std::optional<ImuRatePrediction> LiveRunner::predictNewest() {
  std::optional<ImuRatePrediction> p = predictLatestProcessed();
  if (!p || queue_.queued(SensorStream::kImu) == 0 || !last_processed_imu_) return p;
  // The queued IMU samples after the prediction, from the last processed one
  // (the propagator interpolates from the sample at or before the start).
  std::vector<ImuSample> samples{*last_processed_imu_};
  queue_.forEachQueued([&](const SensorSample& s) {
    if (const ImuSample* imu = std::get_if<ImuSample>(&s); imu && imu->t_ns > samples.back().t_ns)
      samples.push_back(*imu);
  });
  if (samples.back().t_ns <= p->t_ns) return p;
  const ImuPropagation ahead = pipeline_.estimator().propagator().propagateImu(p->x, p->x, samples, p->t_ns,
                                                                               samples.back().t_ns);
  p->t_ns = samples.back().t_ns;
  p->x = ahead.imu;
  p->P_imu = ahead.Phi * p->P_imu * ahead.Phi.transpose() + ahead.Qd;
  p->T_G_O = p->x.pose() * pipeline_.calibration().T_I_O;
  p->P_O = pipeline_.estimator().odometerPoseCovariance(
      p->x, p->P_imu.topLeftCorner<ImuErr::kPoseDim, ImuErr::kPoseDim>());
  return p;
}

}  // namespace skidvio
