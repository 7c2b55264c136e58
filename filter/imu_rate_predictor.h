#pragma once
/// The filter's mean between updates, at IMU rate (`skidvio run --imu-rate`,
/// docs/outputs.md): the IMU state of the last update (keyframe or
/// zero-velocity update) carried forward, mean only, through every IMU sample
/// since, with the propagator's own integration (ImuPropagator::predictMean,
/// DESIGN.md section 5). The covariance is not touched and nothing is updated:
/// this is what the filter would predict at that sample, and at the next
/// keyframe time it equals the propagated mean before that keyframe's updates.
///
/// Incremental: a call integrates only the samples that arrived since the
/// previous call; when the filter's mean or time changed (an update, a reset),
/// it restarts from the filter. Costs nothing unless called.
#include <vector>

#include "core/sensor_data.h"
#include "core/types.h"
#include "filter/imu_propagator.h"
#include "filter/imu_state.h"

namespace skidvio {

class ImuRatePredictor {
 public:
  /// The IMU mean at max(t_filter_ns, samples.back().t_ns), given the filter's
  /// mean x_filter at t_filter_ns. `samples`: sorted by time and covering
  /// [t_filter_ns, latest] (the estimator's buffer). Throws
  /// std::invalid_argument when samples is empty (ImuPropagator::predictMean).
  const ImuState& predict(const ImuState& x_filter, TimeNs t_filter_ns, const std::vector<ImuSample>& samples,
                          const ImuPropagator& propagator);

  /// Time of the last prediction (ns); -1 before the first.
  TimeNs timeNs() const { return t_ns_; }

  /// The IMU block of the covariance (15x15, ImuErr order) at timeNs(): the
  /// filter's P_filter (of the x_filter last given to predict) carried
  /// through the same samples, P <- Phi P Phi^T + Qd
  /// (ImuPropagator::propagateImu, Phi at the current estimates rather than
  /// FEJ: an output, never fed back). Exact for the marginal of the IMU
  /// block, which the other states do not enter. Call after predict;
  /// incremental like it.
  const Mat15& covariance(const Mat15& P_filter, const std::vector<ImuSample>& samples,
                          const ImuPropagator& propagator);

 private:
  ImuState base_;          ///< the filter's mean the prediction started from
  TimeNs base_t_ns_ = -1;  ///< and its time
  long restarts_ = 0;      ///< counts the restarts from the filter
  ImuState x_;             ///< the prediction at t_ns_
  TimeNs t_ns_ = -1;
  // The covariance, propagated up to cov_t_ns_ from the restart cov_restart_.
  Mat15 P_ = Mat15::Zero();
  ImuState cov_x_;
  TimeNs cov_t_ns_ = -1;
  long cov_restart_ = -1;
};

}  // namespace skidvio
