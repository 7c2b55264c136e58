#include "tools/eval/dead_reckoning.h"

#include <cmath>
#include <stdexcept>

namespace skidvio {
namespace {

/// Planar pose integrated sample by sample.
class PlanarIntegrator {
 public:
  StampedPose pose(TimeNs t_ns) const {
    StampedPose s;
    s.t_ns = t_ns;
    s.T = Pose(Mat3(Eigen::AngleAxisd(yaw_, Vec3::UnitZ())), Vec3(x_, y_, 0.0));
    return s;
  }

  /// Moves for dt_s with the mean speed and yaw rate of the interval's ends.
  void step(double dt_s, double speed_mps, double yaw_rate_rps) {
    const double heading = yaw_ + 0.5 * yaw_rate_rps * dt_s;
    x_ += speed_mps * dt_s * std::cos(heading);
    y_ += speed_mps * dt_s * std::sin(heading);
    yaw_ += yaw_rate_rps * dt_s;
  }

 private:
  double x_ = 0.0, y_ = 0.0, yaw_ = 0.0;
};

double forwardSpeed(const WheelSample& s) { return 0.5 * (s.v_left + s.v_right); }

}  // namespace

std::vector<StampedPose> deadReckonWheelGyro(const std::vector<ImuSample>& imu, const std::vector<WheelSample>& wheels,
                                             const Mat3& R_O_I, const Vec3& gyro_bias_I,
                                             double wheel_time_offset_s) {
  std::vector<StampedPose> trajectory;
  deadReckonWheelGyro(sourceOf(imu), sourceOf(wheels), R_O_I, gyro_bias_I, wheel_time_offset_s,
                      [&](const StampedPose& T) { trajectory.push_back(T); });
  return trajectory;
}

void deadReckonWheelGyro(SampleSource<ImuSample> imu, SampleSource<WheelSample> wheels, const Mat3& R_O_I,
                         const Vec3& gyro_bias_I, double wheel_time_offset_s, const PoseSink& sink) {
  // The wheel sample at or before the IMU stamp (on the IMU clock) and the
  // one after it, read ahead as the IMU stamps move on.
  WheelSample wheel, next_wheel;
  if (!wheels(wheel)) return;
  bool has_next = wheels(next_wheel);
  const TimeNs offset_ns = fromSeconds(wheel_time_offset_s);
  const TimeNs first_wheel_ns = wheel.t_ns;
  const Vec3 yaw_axis_I = R_O_I.row(2).transpose();
  PlanarIntegrator integrator;
  bool started = false;
  double last_speed = 0.0, last_yaw_rate = 0.0;
  TimeNs last_t_ns = 0;
  for (ImuSample s; imu(s);) {
    if (s.t_ns < first_wheel_ns + offset_ns) continue;
    while (has_next && next_wheel.t_ns + offset_ns <= s.t_ns) {
      wheel = next_wheel;
      has_next = wheels(next_wheel);
    }
    if (!has_next && s.t_ns > wheel.t_ns + offset_ns) continue;  // after the last wheel sample
    double speed = forwardSpeed(wheel);
    if (has_next) {
      const double a = toSeconds(s.t_ns - wheel.t_ns - offset_ns) / toSeconds(next_wheel.t_ns - wheel.t_ns);
      speed += a * (forwardSpeed(next_wheel) - speed);
    }
    const double yaw_rate = yaw_axis_I.dot(s.w_m - gyro_bias_I);
    if (started) {
      integrator.step(toSeconds(s.t_ns - last_t_ns), 0.5 * (speed + last_speed), 0.5 * (yaw_rate + last_yaw_rate));
    }
    started = true;
    sink(integrator.pose(s.t_ns));
    last_speed = speed;
    last_yaw_rate = yaw_rate;
    last_t_ns = s.t_ns;
  }
}

std::vector<StampedPose> deadReckonWheels(const std::vector<WheelSample>& wheels, double b_eff) {
  std::vector<StampedPose> trajectory;
  deadReckonWheels(sourceOf(wheels), b_eff, [&](const StampedPose& T) { trajectory.push_back(T); });
  return trajectory;
}

void deadReckonWheels(SampleSource<WheelSample> wheels, double b_eff, const PoseSink& sink) {
  if (std::abs(b_eff) < 0.01) {
    throw std::invalid_argument("deadReckonWheels: effective track " + std::to_string(b_eff) + " m is below 1 cm");
  }
  PlanarIntegrator integrator;
  WheelSample a, b;
  if (!wheels(a)) return;
  sink(integrator.pose(a.t_ns));
  for (; wheels(b); a = b) {
    const double yaw_rate = 0.5 * ((a.v_right - a.v_left) + (b.v_right - b.v_left)) / b_eff;
    integrator.step(toSeconds(b.t_ns - a.t_ns), 0.5 * (forwardSpeed(a) + forwardSpeed(b)), yaw_rate);
    sink(integrator.pose(b.t_ns));
  }
}

}  // namespace skidvio
