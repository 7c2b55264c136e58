// skidvio doctor DATASET [--config FILE] [--patch-out FILE] [--json FILE]:
// measure a dataset (rates, still periods, IMU noise, gravity, gyro against
// wheel yaw rate, camera) against its config, print a verdict per finding and
// a suggested config patch (docs/doctor.md). Exit 0 when it could analyse,
// 1 when a finding fails, 2 on bad input.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>

#include "core/dataset.h"
#include "core/error.h"
#include "tools/cli/commands.h"
#include "tools/doctor/dataset_doctor.h"
#include "tools/doctor/doctor_inputs.h"
#include "tools/run/run_config.h"

namespace skidvio::cli {
namespace {

struct DoctorArgs {
  std::string dataset, config, patch_out, json;
};

void writeText(const std::string& path, const std::string& text, const std::string& what) {
  std::ofstream out(path);
  out << text;
  out.close();
  if (!out) throw InputError(path, "cannot write the " + what);
}

int doctor(const DoctorArgs& a) {
  const Dataset dataset(a.dataset);
  std::string config_path = a.config;
  if (config_path.empty()) {
    config_path = (dataset.layout().root / "config.yaml").string();
    if (!std::filesystem::exists(config_path)) {
      throw InputError(a.dataset, "no --config given and the dataset has no config.yaml");
    }
  }
  const RunConfig run_config = loadRunConfig(config_path);
  DoctorConfig config;
  config.robot = run_config.base.robot;
  config.still.detector = run_config.filter.initialization.still;
  config.still.window_s = run_config.filter.still_window_s;
  config.frontend = run_config.frontend;

  const DoctorInputs inputs = readDoctorInputs(dataset, config.frontend);
  const DoctorReport report = diagnoseDataset(inputs, config, a.dataset, config_path);
  std::cout << doctorReportText(report);
  if (!a.patch_out.empty()) {
    writeText(a.patch_out, report.patch_yaml, "config patch");
    std::cout << "patch written to " << a.patch_out << "\n";
  }
  if (!a.json.empty()) {
    writeText(a.json, doctorReportJson(report), "JSON report");
    std::cout << "findings written to " << a.json << "\n";
  }
  return report.worst() == Verdict::kFail ? 1 : 0;
}

}  // namespace

void addDoctorCommand(CLI::App& app, Commands& commands) {
  CLI::App* sub = app.add_subcommand(
      "doctor", "Measure a dataset against its config (rates, IMU noise, gravity, wheel time offset and track, "
                "camera) and suggest a config patch");
  auto args = std::make_shared<DoctorArgs>();
  sub->add_option("DATASET", args->dataset, "dataset folder (imu0/, wheel0/, optional cam0/, gps0/)")->required();
  sub->add_option("--config", args->config, "config file (default: the dataset's config.yaml)");
  sub->add_option("--patch-out", args->patch_out, "write the suggested config patch (YAML) to this file");
  sub->add_option("--json", args->json, "write every finding with its numbers as JSON to this file");
  sub->footer(
      "Exit status: 0 analysed (warnings allowed), 1 a finding failed, 2 bad input. Findings and verdict rules: "
      "docs/doctor.md.");
  commands.push_back({sub, [args]() { return doctor(*args); }});
}

}  // namespace skidvio::cli
