#include "tools/run/wheel_time_offset.h"

#include <cmath>
#include <stdexcept>

#include "tools/doctor/yaw_rate_alignment.h"

namespace skidvio {

bool WheelTimeOffset::differs() const {
  return reliable && std::abs(measured_s - configured_s) > kMaxOffsetDisagreementS;
}

namespace {

/// align(yaw_axis_I, b_eff): the yaw rates aligned (alignYawRates) on some streams.
template <typename Align>
std::optional<WheelTimeOffset> measure(const RunConfig& config, const Align& align) {
  const RobotConfig& robot = config.base.robot;
  const Xi& xi = robot.kinematics.xi_prior;
  // O's z in I; the bias is unknown here and a constant does not move the
  // correlation's peak.
  const Vec3 yaw_axis_I = robot.T_I_O.R.col(2);
  YawRateAlignment a;
  try {
    a = align(yaw_axis_I, xi(XiIndex::Y_l) - xi(XiIndex::Y_r));
  } catch (const std::invalid_argument&) {
    return std::nullopt;  // the streams overlap too little
  }
  if (a.grid_samples == 0) return std::nullopt;
  WheelTimeOffset out;
  out.measured_s = a.suggestedTimeOffsetS();
  out.correlation = a.raw.correlation;
  out.configured_s = robot.wheels.time_offset_s;
  constexpr double kMinYawRateStd = 0.02;  // rad/s: below it the robot barely turned
  out.reliable = a.gyro_yaw_rate_std >= kMinYawRateStd && a.raw.correlation >= 0.5 && !a.raw.lag_at_limit;
  return out;
}

}  // namespace

std::optional<WheelTimeOffset> measureWheelTimeOffset(const std::vector<ImuSample>& imu,
                                                      const std::vector<WheelSample>& wheels, const RunConfig& config) {
  return measure(config, [&](const Vec3& yaw_axis_I, double b_eff) {
    return alignYawRates(sourceOf(imu), sourceOf(wheels), yaw_axis_I, Vec3::Zero(), b_eff);
  });
}

std::optional<WheelTimeOffset> measureWheelTimeOffset(const Dataset& dataset, const RunConfig& config) {
  return measure(config, [&](const Vec3& yaw_axis_I, double b_eff) {
    return alignYawRates(readerSource(dataset.openImu()), readerSource(dataset.openWheels()), yaw_axis_I,
                         Vec3::Zero(), b_eff);
  });
}

}  // namespace skidvio
