#include "tools/run/imu_rate_trajectory.h"

#include <algorithm>

namespace skidvio {

ImuRateTrajectoryWriter::ImuRateTrajectoryWriter(const std::filesystem::path& file, double hold_s)
    : tum_(file), hold_ns_(fromSeconds(std::max(0.0, hold_s))) {}

void ImuRateTrajectoryWriter::writeOld() {
  while (held_.size() > 1 && held_.front().t_ns < held_.back().t_ns - hold_ns_) {
    tum_.write(held_.front());
    held_.pop_front();
  }
}

void ImuRateTrajectoryWriter::addImuPose(const StampedPose& T_G_O) {
  if (!held_.empty() && T_G_O.t_ns <= held_.back().t_ns) return;
  held_.push_back(T_G_O);
  writeOld();
}

void ImuRateTrajectoryWriter::addKeyframePose(const StampedPose& T_G_O) {
  if (!held_.empty() && T_G_O.t_ns < held_.front().t_ns) {
    ++keyframes_out_of_order_;
    return;
  }
  const auto at = std::lower_bound(held_.begin(), held_.end(), T_G_O.t_ns,
                                   [](const StampedPose& p, TimeNs t) { return p.t_ns < t; });
  if (at != held_.end() && at->t_ns == T_G_O.t_ns) {
    *at = T_G_O;  // the updated pose wins over the prediction
    return;
  }
  held_.insert(at, T_G_O);
  writeOld();
}

void ImuRateTrajectoryWriter::close() {
  for (const StampedPose& p : held_) tum_.write(p);
  held_.clear();
  tum_.close();
}

double imuRateHoldS(const CameraTimeOffsetOptions& t_d) {
  constexpr double kImuSpacingS = 0.25;
  // With t_d a camera keyframe also waits for half its rate window (gyroRateAround).
  return kImuSpacingS + (t_d.estimate ? t_d.max_abs_s + 0.5 * t_d.rate_window_s : 0.0);
}

}  // namespace skidvio
