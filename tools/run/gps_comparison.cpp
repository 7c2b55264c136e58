#include "tools/run/gps_comparison.h"

#include <algorithm>
#include <functional>
#include <utility>

#include <nlohmann/json.hpp>

#include "tools/eval/dead_reckoning.h"
#include "tools/eval/gps_error.h"
#include "tools/eval/samples_around.h"

namespace skidvio {
namespace {

/// A trajectory produced pose by pose into the sink it is given.
using StreamedTrajectory = std::function<void(const PoseSink&)>;

/// Scores the trajectory without holding it: gpsError interpolates it only
/// between the poses around the GPS stamps (samples_around.h), and the path
/// is summed on the way. A dead reckoning at IMU rate over a long run would
/// otherwise be the biggest thing in memory.
GpsScore score(const std::string& name, const StreamedTrajectory& trajectory, const std::vector<GpsSample>& gps) {
  std::vector<TimeNs> gps_stamps;
  gps_stamps.reserve(gps.size());
  for (const GpsSample& g : gps) gps_stamps.push_back(g.t_ns);
  SamplesAround<StampedPose> around(std::move(gps_stamps));
  GpsScore s;
  s.name = name;
  Vec3 previous_p = Vec3::Zero();
  trajectory([&](const StampedPose& T) {
    if (around.count() > 0) s.path_m += (T.T.p - previous_p).head<2>().norm();
    previous_p = T.T.p;
    around.add(T);
  });
  if (around.count() < 2) return {name};
  const GpsError e = gpsError(around.take(), gps, Alignment::kPosYaw);
  s.gps_samples = e.count;
  s.rmse_horizontal_m = e.rmse_horizontal;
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
                                            const std::vector<GpsSample>& gps, const Dataset& dataset,
                                            const RunConfig& config) {
  if (gps.empty() || estimate.empty()) return std::nullopt;
  const RobotConfig& robot = config.base.robot;
  GpsComparison c;
  c.estimate = score(
      "skidvio (keyframes)", [&](const PoseSink& sink) { std::for_each(estimate.begin(), estimate.end(), sink); }, gps);
  c.wheel_gyro = score(
      "wheels + gyro, 2-D",
      [&](const PoseSink& sink) {
        deadReckonWheelGyro(readerSource(dataset.openImu()), readerSource(dataset.openWheels()),
                            robot.T_I_O.R.transpose(), Vec3::Zero(), robot.wheels.time_offset_s, sink);
      },
      gps);
  const double b_eff = robot.kinematics.xi_prior(XiIndex::Y_l) - robot.kinematics.xi_prior(XiIndex::Y_r);
  c.wheels_only = score(
      "wheels alone, 2-D", [&](const PoseSink& sink) { deadReckonWheels(readerSource(dataset.openWheels()), b_eff, sink); },
      gps);
  return c;
}

}  // namespace skidvio
