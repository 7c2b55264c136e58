#pragma once
/// A run against the dataset's GPS, beside what the wheels and the gyro give
/// without any filter (issue 18): the 2-D wheel + gyro dead reckoning and
/// the wheels alone on the same data (tools/eval/dead_reckoning.h), all
/// scored the same way: horizontal RMSE after a pos-yaw fit to the GPS
/// (tools/eval/gps_error.h). So every report on real data says what the
/// filter adds.
#include <optional>
#include <string>
#include <vector>

#include "core/dataset.h"
#include "core/sensor_data.h"
#include "tools/run/run_config.h"

namespace skidvio {

struct GpsScore {
  std::string name;
  int gps_samples = 0;           ///< GPS samples inside the trajectory's span
  double rmse_horizontal_m = 0.0;
  double path_m = 0.0;           ///< planar path length of the trajectory
};

struct GpsComparison {
  GpsScore estimate;     ///< the run's keyframes
  GpsScore wheel_gyro;   ///< wheel speed + raw gyro yaw rate (bias 0), wheels.time_offset_s applied
  GpsScore wheels_only;  ///< wheel speeds, yaw rate through b_eff = Y_l - Y_r of the xi prior
};

/// gps_comparison.json of `skidvio run`: one object per trajectory
/// (estimate, wheel_gyro, wheels_only) with name, gps_samples,
/// rmse_horizontal_m and path_m.
std::string gpsComparisonJson(const GpsComparison& c);

/// estimate: the run's keyframe poses T_G_O; nullopt when it or `gps` is
/// empty. The dead reckonings stream the dataset's imu0 and wheel0 files and
/// keep only their poses around the GPS stamps (samples_around.h).
std::optional<GpsComparison> compareWithGps(const std::vector<StampedPose>& estimate,
                                            const std::vector<GpsSample>& gps, const Dataset& dataset,
                                            const RunConfig& config);

}  // namespace skidvio
