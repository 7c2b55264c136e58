#pragma once
/// The robot's forward axis in the IMU frame, from driving (docs/doctor.md
/// "Gravity"): when the robot speeds up or brakes, the accelerometer's
/// horizontal part follows the derivative of the wheels' forward speed along
/// O's x. Gravity fixes only O's z in I; this fixes the rotation about it.
#include <vector>

#include "core/sensor_data.h"

namespace skidvio {

struct ForwardAxisEstimate {
  bool valid = false;
  Vec3 forward_I = Vec3::UnitX();  ///< unit, frame I, perpendicular to up_I
  /// Correlation of the accelerometer along forward_I with the wheels'
  /// forward acceleration (1: explained perfectly).
  double correlation = 0.0;
  double wheel_accel_std = 0.0;  ///< m/s^2, how much the speed changed
};

/// Least-squares fit of the horizontal specific force (frame I, the part
/// perpendicular to the unit up_I, mean removed) on d/dt of the wheels'
/// forward speed (v_l + v_r) / 2 and on the centripetal v * (gyro about up_I),
/// all on a 20 Hz grid. The wheel stamps are
/// shifted by wheel_time_offset_s first, and both signals get the same
/// centred moving average of smoothing_s (at least 0.5 s, which also calms
/// the vibration), so a smoothed wheel stream still lines up.
ForwardAxisEstimate estimateForwardAxis(const std::vector<ImuSample>& imu, const std::vector<WheelSample>& wheels,
                                        const Vec3& up_I, double wheel_time_offset_s, double smoothing_s);

}  // namespace skidvio
