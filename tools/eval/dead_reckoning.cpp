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
  if (wheels.empty()) return trajectory;
  const TimeNs offset_ns = fromSeconds(wheel_time_offset_s);
  const Vec3 yaw_axis_I = R_O_I.row(2).transpose();
  PlanarIntegrator integrator;
  std::size_t j = 0;  // wheels[j] <= t < wheels[j + 1] on the IMU clock
  bool started = false;
  double last_speed = 0.0, last_yaw_rate = 0.0;
  TimeNs last_t_ns = 0;
  for (const ImuSample& s : imu) {
    if (s.t_ns < wheels.front().t_ns + offset_ns || s.t_ns > wheels.back().t_ns + offset_ns) continue;
    while (j + 1 < wheels.size() && wheels[j + 1].t_ns + offset_ns <= s.t_ns) ++j;
    double speed = forwardSpeed(wheels[j]);
    if (j + 1 < wheels.size()) {
      const double a = toSeconds(s.t_ns - wheels[j].t_ns - offset_ns) / toSeconds(wheels[j + 1].t_ns - wheels[j].t_ns);
      speed += a * (forwardSpeed(wheels[j + 1]) - speed);
    }
    const double yaw_rate = yaw_axis_I.dot(s.w_m - gyro_bias_I);
    if (started) {
      integrator.step(toSeconds(s.t_ns - last_t_ns), 0.5 * (speed + last_speed), 0.5 * (yaw_rate + last_yaw_rate));
    }
    started = true;
    trajectory.push_back(integrator.pose(s.t_ns));
    last_speed = speed;
    last_yaw_rate = yaw_rate;
    last_t_ns = s.t_ns;
  }
  return trajectory;
}

std::vector<StampedPose> deadReckonWheels(const std::vector<WheelSample>& wheels, double b_eff) {
  if (std::abs(b_eff) < 0.01) {
    throw std::invalid_argument("deadReckonWheels: effective track " + std::to_string(b_eff) + " m is below 1 cm");
  }
  std::vector<StampedPose> trajectory;
  PlanarIntegrator integrator;
  for (std::size_t k = 0; k < wheels.size(); ++k) {
    if (k > 0) {
      const WheelSample& a = wheels[k - 1];
      const WheelSample& b = wheels[k];
      const double yaw_rate = 0.5 * ((a.v_right - a.v_left) + (b.v_right - b.v_left)) / b_eff;
      integrator.step(toSeconds(b.t_ns - a.t_ns), 0.5 * (forwardSpeed(a) + forwardSpeed(b)), yaw_rate);
    }
    trajectory.push_back(integrator.pose(wheels[k].t_ns));
  }
  return trajectory;
}

}  // namespace skidvio
