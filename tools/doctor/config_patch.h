#pragma once
/// The config changes the doctor suggests (docs/doctor.md "Config patch"):
/// only the keys whose measured value disagrees with the config, each with a
/// `# reason` comment, as YAML that can be merged into the robot config.
#include <optional>
#include <string>

#include "core/icr_model.h"
#include "core/pose.h"

namespace skidvio {

/// A suggested value and why.
template <typename T>
struct Suggestion {
  T value;
  std::string reason;
};

struct ConfigPatch {
  std::optional<Suggestion<double>> imu_rate_hz;
  std::optional<Suggestion<double>> gyroscope_noise_density;
  std::optional<Suggestion<double>> accelerometer_noise_density;
  std::optional<Suggestion<double>> wheels_rate_hz;
  std::optional<Suggestion<double>> wheels_time_offset_s;
  std::optional<Suggestion<Xi>> xi_prior;
  std::optional<Suggestion<double>> camera_rate_hz;
  std::optional<Suggestion<Pose>> T_I_O;

  bool empty() const;
};

/// The patch as YAML, sections in the config's order (imu, wheels,
/// kinematics, camera, T_I_O), preceded by `header` comment lines; an empty
/// patch is the header and a comment saying there is nothing to change.
std::string configPatchYaml(const ConfigPatch& patch, const std::string& header);

/// `value` rounded to `digits` significant digits, so a patch reads 4.61e-4
/// rather than every digit of a measurement.
double roundSignificant(double value, int digits = 3);

}  // namespace skidvio
