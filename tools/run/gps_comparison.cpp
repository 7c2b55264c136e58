#include "tools/run/gps_comparison.h"

#include <nlohmann/json.hpp>

#include "tools/eval/dead_reckoning.h"
#include "tools/eval/gps_error.h"

namespace skidvio {
namespace {

GpsScore score(const std::string& name, const std::vector<StampedPose>& trajectory, const std::vector<GpsSample>& gps) {
  GpsScore s;
  s.name = name;
  if (trajectory.size() < 2) return s;
  const GpsError e = gpsError(trajectory, gps, Alignment::kPosYaw);
  s.gps_samples = e.count;
  s.rmse_horizontal_m = e.rmse_horizontal;
  for (std::size_t k = 1; k < trajectory.size(); ++k)
    s.path_m += (trajectory[k].T.p - trajectory[k - 1].T.p).head<2>().norm();
  return s;
}

}  // namespace

std::string gpsComparisonJson(const GpsComparison& c) {
  nlohmann::json j;
  auto entry = [](const GpsScore& s) {
    return nlohmann::json{{"name", s.name},
                          {"gps_samples", s.gps_samples},
                          {"rmse_horizontal_m", s.rmse_horizontal_m},
                          {"path_m", s.path_m}};
  };
  j["estimate"] = entry(c.estimate);
  j["wheel_gyro"] = entry(c.wheel_gyro);
  j["wheels_only"] = entry(c.wheels_only);
  return j.dump(2) + "\n";
}

std::optional<GpsComparison> compareWithGps(const std::vector<StampedPose>& estimate,
                                            const std::vector<GpsSample>& gps, const std::vector<ImuSample>& imu,
                                            const std::vector<WheelSample>& wheels, const RunConfig& config) {
  if (gps.empty() || estimate.empty()) return std::nullopt;
  const RobotConfig& robot = config.base.robot;
  GpsComparison c;
  c.estimate = score("skidvio (keyframes)", estimate, gps);
  c.wheel_gyro = score("wheels + gyro, 2-D",
                       deadReckonWheelGyro(imu, wheels, robot.T_I_O.R.transpose(), Vec3::Zero(),
                                           robot.wheels.time_offset_s),
                       gps);
  const Xi& xi = robot.kinematics.xi_prior;
  c.wheels_only = score("wheels alone, 2-D", deadReckonWheels(wheels, xi(XiIndex::Y_l) - xi(XiIndex::Y_r)), gps);
  return c;
}

}  // namespace skidvio
