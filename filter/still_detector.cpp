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
  Vec3 w_sq = Vec3::Zero();
  for (const ImuSample& m : imu) {
    const Vec3 d = m.w_m - s.mean_w_m;
    s.max_gyro_dev = std::max(s.max_gyro_dev, d.norm());
    w_sq += d.cwiseProduct(d);
  }
  s.max_gyro_axis_std = std::sqrt(w_sq.maxCoeff() / count);
  // White-noise sigma per sample at the window's own spacing (a 30 Hz IMU
  // averages its noise over 33 ms: a larger sigma per sample than at 200 Hz).
  const double dt = toSeconds(imu.back().t_ns - imu.front().t_ns) / (count - 1.0);
  if (dt > 0.0) {
    s.gyro_sigma = options.gyro_noise_density / std::sqrt(dt);
    s.accel_sigma = options.accel_noise_density / std::sqrt(dt);
  }
  const double gyro_std_limit = std::max(options.max_gyro_std, options.noise_factor * s.gyro_sigma);
  const double gyro_spike_limit = std::max(options.max_gyro_norm, options.spike_factor * s.gyro_sigma);
  const double accel_std_limit = std::max(options.max_accel_std, options.noise_factor * s.accel_sigma);
  s.still = s.max_wheel_speed <= options.max_wheel_speed && s.max_gyro_axis_std <= gyro_std_limit &&
            s.max_gyro_dev <= gyro_spike_limit && s.accel_norm_std <= accel_std_limit;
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
    // The trailing mean against the window's: white noise moves it by
    // sigma / sqrt(recent samples) per axis.
    s.recent_accel_change = (recent_a / recent_imu - s.mean_a_m).norm();
    const double limit = std::max(options.max_accel_std, options.noise_factor * s.accel_sigma / std::sqrt(recent_imu));
    s.still = s.still && s.recent_accel_change <= limit;
  }
  return s;
}

}  // namespace skidvio
