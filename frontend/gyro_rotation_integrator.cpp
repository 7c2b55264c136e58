#include "frontend/gyro_rotation_integrator.h"

#include <algorithm>

#include "core/so3.h"

namespace skidvio {

void GyroRotationIntegrator::restart(TimeNs t_ns) {
  started_ = true;
  start_ns_ = t_ns;
  R_I0_I_.setIdentity();
}

void GyroRotationIntegrator::add(const ImuSample& sample, const Vec3& b_g) {
  const Vec3 w = sample.w_m - b_g;
  if (has_last_ && sample.t_ns <= last_t_ns_) return;
  if (has_last_ && started_) {
    const TimeNs from = std::max(last_t_ns_, start_ns_);
    if (sample.t_ns > from) R_I0_I_ = R_I0_I_ * Exp(0.5 * (last_w_ + w) * toSeconds(sample.t_ns - from));
  }
  has_last_ = true;
  last_t_ns_ = sample.t_ns;
  last_w_ = w;
}

Mat3 GyroRotationIntegrator::rotationAt(TimeNs t_ns) const {
  if (!has_last_) return R_I0_I_;
  const TimeNs from = std::max(last_t_ns_, start_ns_);
  if (t_ns <= from) return R_I0_I_;
  return R_I0_I_ * Exp(last_w_ * toSeconds(t_ns - from));
}

Mat3 cameraRotationFromImu(const Mat3& R_I0_I1, const Mat3& R_I_C) {
  return (R_I_C.transpose() * R_I0_I1 * R_I_C).transpose();
}

}  // namespace skidvio
