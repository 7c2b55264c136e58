#include "filter/still_detector.h"

#include <algorithm>
#include <cmath>

namespace skidvio {

StillStats detectStill(const std::vector<ImuSample>& imu, const std::vector<WheelSample>& wheels,
                       const StillDetectorOptions& options) {
  StillStats s;
  s.imu_samples = static_cast<int>(imu.size());
  s.wheel_samples = static_cast<int>(wheels.size());
  if (imu.size() < 2 || wheels.empty()) return s;
  // The mean, not every sample: encoder noise makes single samples of a
  // parked robot non-zero, and the gyro and accelerometer catch oscillation.
  double sum_l = 0.0, sum_r = 0.0;
  for (const WheelSample& w : wheels) {
    sum_l += w.v_left;
    sum_r += w.v_right;
  }
  s.max_wheel_speed = std::max(std::abs(sum_l), std::abs(sum_r)) / static_cast<double>(wheels.size());
  double norm_sum = 0.0, norm_sq_sum = 0.0;
  for (const ImuSample& m : imu) {
    s.mean_w_m += m.w_m;
    s.mean_a_m += m.a_m;
    const double n = m.a_m.norm();
    norm_sum += n;
    norm_sq_sum += n * n;
  }
  const double count = static_cast<double>(imu.size());
  s.mean_w_m /= count;
  s.mean_a_m /= count;
  const double mean_norm = norm_sum / count;
  s.accel_norm_std = std::sqrt(std::max(0.0, norm_sq_sum / count - mean_norm * mean_norm));
  for (const ImuSample& m : imu) s.max_gyro_dev = std::max(s.max_gyro_dev, (m.w_m - s.mean_w_m).norm());
  s.still = s.max_wheel_speed <= options.max_wheel_speed && s.max_gyro_dev <= options.max_gyro_norm &&
            s.accel_norm_std <= options.max_accel_std;
  if (options.recent_s <= 0.0 || !s.still) return s;

  // The trailing part of the window (see StillDetectorOptions::recent_s).
  const TimeNs t_end = std::max(imu.back().t_ns, wheels.back().t_ns);
  const TimeNs t_recent = t_end - fromSeconds(options.recent_s);
  Vec2 recent_sum = Vec2::Zero();
  int recent_wheels = 0;
  for (const WheelSample& w : wheels) {
    if (w.t_ns < t_recent) continue;
    recent_sum += Vec2(w.v_left, w.v_right);
    ++recent_wheels;
  }
  Vec3 recent_a = Vec3::Zero();
  int recent_imu = 0;
  for (const ImuSample& m : imu) {
    if (m.t_ns < t_recent) continue;
    recent_a += m.a_m;
    ++recent_imu;
  }
  const double window_s = toSeconds(t_end - std::min(imu.front().t_ns, wheels.front().t_ns));
  if (recent_wheels > 0) {
    s.recent_wheel_speed = recent_sum.cwiseAbs().maxCoeff() / recent_wheels;
    const double scale = std::sqrt(std::max(1.0, window_s / options.recent_s));
    s.still = s.still && s.recent_wheel_speed <= options.max_wheel_speed * scale;
  }
  if (recent_imu > 0) {
    s.recent_accel_change = (recent_a / recent_imu - s.mean_a_m).norm();
    s.still = s.still && s.recent_accel_change <= options.max_accel_std;
  }
  return s;
}

}  // namespace skidvio
