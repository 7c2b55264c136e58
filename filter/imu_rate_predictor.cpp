#include "filter/imu_rate_predictor.h"

#include <algorithm>
#include <stdexcept>

namespace skidvio {
namespace {

bool sameMean(const ImuState& a, const ImuState& b) {
  return a.R_G_I == b.R_G_I && a.p_G_I == b.p_G_I && a.v_G_I == b.v_G_I && a.b_g == b.b_g && a.b_a == b.b_a;
}

}  // namespace

const ImuState& ImuRatePredictor::predict(const ImuState& x_filter, TimeNs t_filter_ns,
                                          const std::vector<ImuSample>& samples, const ImuPropagator& propagator) {
  if (samples.empty()) throw std::invalid_argument("ImuRatePredictor: no IMU samples");
  if (t_filter_ns != base_t_ns_ || !sameMean(x_filter, base_)) {
    // A new update (or the first call): start again from the filter's mean.
    base_ = x_filter;
    base_t_ns_ = t_filter_ns;
    ++restarts_;
    x_ = x_filter;
    t_ns_ = t_filter_ns;
  }
  const TimeNs t1_ns = samples.back().t_ns;
  if (t1_ns > t_ns_) {
    // From one sample time to the next this is exactly the propagator's step
    // (the end samples are hit, not interpolated).
    x_ = propagator.predictMean(x_, samples, t_ns_, t1_ns);
    t_ns_ = t1_ns;
  }
  return x_;
}

const Mat15& ImuRatePredictor::covariance(const Mat15& P_filter, const std::vector<ImuSample>& samples,
                                          const ImuPropagator& propagator) {
  if (cov_restart_ != restarts_) {
    cov_restart_ = restarts_;
    P_ = P_filter;
    cov_x_ = base_;
    cov_t_ns_ = base_t_ns_;
  }
  if (t_ns_ > cov_t_ns_) {
    const ImuPropagation step = propagator.propagateImu(cov_x_, cov_x_, samples, cov_t_ns_, t_ns_);
    P_ = step.Phi * P_ * step.Phi.transpose() + step.Qd;
    P_ = 0.5 * (P_ + P_.transpose()).eval();
    cov_x_ = step.imu;
    cov_t_ns_ = t_ns_;
  }
  return P_;
}

}  // namespace skidvio
