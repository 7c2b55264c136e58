#include "tools/run/imu_rate_trajectory.h"

namespace skidvio {

ImuRateTrajectoryWriter::ImuRateTrajectoryWriter(const std::filesystem::path& file) : tum_(file) {}

void ImuRateTrajectoryWriter::hold(const StampedPose& pose) {
  if (held_) tum_.write(*held_);
  held_ = pose;
}

void ImuRateTrajectoryWriter::addImuPose(const StampedPose& T_G_O) {
  if (held_ && T_G_O.t_ns <= held_->t_ns) return;
  hold(T_G_O);
}

void ImuRateTrajectoryWriter::addKeyframePose(const StampedPose& T_G_O) {
  if (held_ && T_G_O.t_ns < held_->t_ns) {
    ++keyframes_out_of_order_;
    return;
  }
  if (held_ && T_G_O.t_ns == held_->t_ns) {
    held_ = T_G_O;  // the updated pose wins over the prediction
    return;
  }
  hold(T_G_O);
}

void ImuRateTrajectoryWriter::close() {
  if (held_) tum_.write(*held_);
  held_.reset();
  tum_.close();
}

}  // namespace skidvio
