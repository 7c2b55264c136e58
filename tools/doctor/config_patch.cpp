#include "tools/doctor/config_patch.h"

#include <cmath>
#include <sstream>

#include "core/config_reader.h"

namespace skidvio {

bool ConfigPatch::empty() const {
  return !imu_rate_hz && !gyroscope_noise_density && !accelerometer_noise_density && !wheels_rate_hz &&
         !wheels_time_offset_s && !xi_prior && !camera_rate_hz && !T_I_O;
}

double roundSignificant(double value, int digits) {
  if (value == 0.0 || !std::isfinite(value)) return value;
  const double scale = std::pow(10.0, digits - 1 - static_cast<int>(std::floor(std::log10(std::abs(value)))));
  return std::round(value * scale) / scale;
}

std::string configPatchYaml(const ConfigPatch& patch, const std::string& header) {
  ConfigWriter out;

  const auto scalar = [&](const std::optional<Suggestion<double>>& s, const char* key) {
    if (s) out.write(key, s->value, s->reason);
  };
  if (patch.imu_rate_hz || patch.gyroscope_noise_density || patch.accelerometer_noise_density) {
    out.beginSection("imu");
    scalar(patch.imu_rate_hz, "rate_hz");
    scalar(patch.gyroscope_noise_density, "gyroscope_noise_density");
    scalar(patch.accelerometer_noise_density, "accelerometer_noise_density");
    out.endSection();
  }
  if (patch.wheels_rate_hz || patch.wheels_time_offset_s) {
    out.beginSection("wheels");
    scalar(patch.wheels_rate_hz, "rate_hz");
    scalar(patch.wheels_time_offset_s, "time_offset_s");
    out.endSection();
  }
  if (patch.xi_prior) {
    out.beginSection("kinematics");
    out.write("xi_prior", patch.xi_prior->value, patch.xi_prior->reason);
    out.endSection();
  }
  if (patch.camera_rate_hz) {
    out.beginSection("camera");
    scalar(patch.camera_rate_hz, "rate_hz");
    out.endSection();
  }
  if (patch.T_I_O) out.writeTransform("T_I_O", patch.T_I_O->value, patch.T_I_O->reason);
  // The header as comment lines of its own (the emitter joins consecutive comments into one line).
  std::string text;
  std::istringstream lines(header);
  for (std::string line; std::getline(lines, line);) text += "# " + line + "\n";
  if (patch.empty()) return text + "# nothing to change: every measured value agrees with the config\n";
  std::string yaml = out.str();
  if (!yaml.empty() && yaml.back() != '\n') yaml += "\n";
  return text + yaml;
}

}  // namespace skidvio
