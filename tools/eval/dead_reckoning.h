#pragma once
/// 2-D dead reckoning of the robot base O from the wheels, with or without
/// the gyro: a baseline for a run's accuracy (docs/doctor.md "Dead
/// reckoning"). The robot moves in the plane of G with the forward speed
/// v = (v_left + v_right) / 2 along O's x and turns about O's z; the pose
/// starts at the identity (G's definition, DESIGN.md section 1), z and tilt
/// stay zero.
#include <functional>
#include <vector>

#include "core/sample_source.h"
#include "core/sensor_data.h"

namespace skidvio {

/// Receives the poses of a dead-reckoned trajectory one by one, in time
/// order: a run's GPS comparison streams the files through it, so a
/// trajectory at IMU rate over hours is never held.
using PoseSink = std::function<void(const StampedPose&)>;

/// Forward speed from the wheels, yaw rate from the gyro about O's z,
/// (R_O_I (w_m - gyro_bias_I)).z, integrated on the IMU stamps (trapezoidal
/// rates, midpoint heading). The wheel stamps are shifted by
/// wheel_time_offset_s (wheels.time_offset_s: added to wheel stamps), and
/// the speed is interpolated linearly at each IMU stamp; IMU samples outside
/// the wheels' span are skipped. One pose T_G_O per IMU stamp used.
std::vector<StampedPose> deadReckonWheelGyro(const std::vector<ImuSample>& imu, const std::vector<WheelSample>& wheels,
                                             const Mat3& R_O_I, const Vec3& gyro_bias_I,
                                             double wheel_time_offset_s = 0.0);
/// The same from streams (each read once, in time order) into `sink`.
void deadReckonWheelGyro(SampleSource<ImuSample> imu, SampleSource<WheelSample> wheels, const Mat3& R_O_I,
                         const Vec3& gyro_bias_I, double wheel_time_offset_s, const PoseSink& sink);

/// Wheels alone: yaw rate (v_right - v_left) / b_eff (b_eff = Y_l - Y_r of
/// xi, m), integrated on the wheel stamps. One pose T_G_O per wheel stamp.
/// Throws std::invalid_argument when |b_eff| is below 1 cm.
std::vector<StampedPose> deadReckonWheels(const std::vector<WheelSample>& wheels, double b_eff);
/// The same from a stream into `sink`.
void deadReckonWheels(SampleSource<WheelSample> wheels, double b_eff, const PoseSink& sink);

}  // namespace skidvio
