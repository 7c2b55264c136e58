#include "filter/initializer.h"

#include <cmath>
#include <stdexcept>

#include "core/sample_window.h"

namespace skidvio {

Mat3 zeroYawAttitudeFromUp(const Vec3& up_O) {
  // R_G_O = Rz(0) Ry(pitch) Rx(roll); its third row R_G_O^T e3 = up_O / |up_O|
  //       = [-sin(pitch), sin(roll) cos(pitch), cos(roll) cos(pitch)].
  const Vec3 z = up_O.normalized();
  const double pitch = std::atan2(-z.x(), std::hypot(z.y(), z.z()));
  const double roll = std::atan2(z.y(), z.z());
  return (Eigen::AngleAxisd(pitch, Vec3::UnitY()) * Eigen::AngleAxisd(roll, Vec3::UnitX())).toRotationMatrix();
}

InitialState initializeState(const std::vector<ImuSample>& imu, const std::vector<WheelSample>& wheels,
                             const Pose& T_I_O, const Xi& xi, const InitializerOptions& options) {
  if (imu.size() < 2 || wheels.size() < 2)
    throw std::invalid_argument("initializeState: needs at least two IMU and two wheel samples");
  InitialState init;
  init.stats = detectStill(imu, wheels, options.still);
  init.from_motion = !init.stats.still;
  init.t_ns = imu.back().t_ns;
  const Mat3 R_O_I = T_I_O.R.transpose();
  const Vec3 f_O = R_O_I * init.stats.mean_a_m;  // mean specific force in O

  Vec3 v_O = Vec3::Zero(), a_O = Vec3::Zero(), w_O = Vec3::Zero();
  if (init.from_motion) {
    // O's velocity at both ends of the window and its mean acceleration in O
    // (transport term w x v included), so that up = f - a.
    const PlanarVelocity first = icrVelocity(xi, wheels.front().v_left, wheels.front().v_right);
    const PlanarVelocity last = icrVelocity(xi, wheels.back().v_left, wheels.back().v_right);
    const double span = std::max(1e-3, toSeconds(wheels.back().t_ns - wheels.front().t_ns));
    v_O = Vec3(last(0), last(1), 0.0);
    w_O = Vec3(0.0, 0.0, last(2));
    const Vec3 v_mid = 0.5 * (Vec3(first(0), first(1), 0.0) + v_O);
    a_O = (v_O - Vec3(first(0), first(1), 0.0)) / span + Vec3(0.0, 0.0, 0.5 * (first(2) + last(2))).cross(v_mid);
  }
  const Mat3 R_G_O = zeroYawAttitudeFromUp(f_O - a_O);
  ImuState& x = init.imu;
  x.R_G_I = R_G_O * R_O_I;
  x.p_G_I = -x.R_G_I * T_I_O.p;  // p_G_O = 0
  // v_G_I = v_G_O - R_G_I (w_I x p_I_O), w_I = R_I_O w_O.
  x.v_G_I = R_G_O * v_O - x.R_G_I * (T_I_O.R * w_O).cross(T_I_O.p);
  x.b_g = init.from_motion ? Vec3::Zero() : init.stats.mean_w_m;
  x.b_a = Vec3::Zero();

  // Tilt uncertainty in O's roll/pitch, none in yaw; rotated into I (dtheta is in I).
  const Vec3 var_tilt_O(options.sigma_roll_pitch * options.sigma_roll_pitch,
                        options.sigma_roll_pitch * options.sigma_roll_pitch, options.sigma_yaw * options.sigma_yaw);
  const double sigma_v = init.from_motion ? options.sigma_velocity_moving : options.sigma_velocity_still;
  const double sigma_bg = init.from_motion ? options.sigma_gyro_bias_moving : options.sigma_gyro_bias_still;
  init.P.setZero();
  init.P.block<3, 3>(ImuErr::kTheta, ImuErr::kTheta) = T_I_O.R * var_tilt_O.asDiagonal() * R_O_I;
  init.P.block<3, 3>(ImuErr::kPos, ImuErr::kPos).diagonal().setConstant(options.sigma_position * options.sigma_position);
  init.P.block<3, 3>(ImuErr::kVel, ImuErr::kVel).diagonal().setConstant(sigma_v * sigma_v);
  init.P.block<3, 3>(ImuErr::kBg, ImuErr::kBg).diagonal().setConstant(sigma_bg * sigma_bg);
  init.P.block<3, 3>(ImuErr::kBa, ImuErr::kBa).diagonal().setConstant(options.sigma_accel_bias * options.sigma_accel_bias);
  return init;
}

std::optional<InitialState> initializeFromRecent(const std::vector<ImuSample>& imu_buffer,
                                                 const std::vector<WheelSample>& wheel_buffer, double window_s,
                                                 const Pose& T_I_O, const Xi& xi, const InitializerOptions& options) {
  if (imu_buffer.size() < 2 || wheel_buffer.size() < 2) return std::nullopt;
  const TimeNs t = imu_buffer.back().t_ns;
  const TimeNs t0 = t - fromSeconds(window_s);
  if (imu_buffer.front().t_ns > t0 || wheel_buffer.front().t_ns > t0) return std::nullopt;  // not enough data yet
  const std::vector<ImuSample> imu = samplesBetween(imu_buffer, t0, t);
  const std::vector<WheelSample> wheels = samplesBetween(wheel_buffer, t0, t);
  if (imu.size() < 2 || wheels.size() < 2) return std::nullopt;
  return initializeState(imu, wheels, T_I_O, xi, options);
}

}  // namespace skidvio
