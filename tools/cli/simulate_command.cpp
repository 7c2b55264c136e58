// skidvio simulate --scenario NAME --seed N --out DIR [--config robot.yaml]
// [--scenario-file scenario.yaml] [--force]: write a simulated dataset folder
// with ground truth (docs/simulator.md). Progress on stderr, a summary on stdout.
#include <chrono>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <string>

#include "core/config_file.h"
#include "core/error.h"
#include "tools/cli/commands.h"
#include "tools/cli/default_paths.h"
#include "tools/sim/dataset_export.h"
#include "tools/sim/simulator.h"

namespace skidvio::cli {

namespace {

struct SimulateArgs {
  std::string scenario;
  std::uint64_t seed = 1;
  std::string out;
  std::string config;
  std::string scenario_file;
  bool force = false;
};

int runSimulate(const SimulateArgs& a, bool seed_given, bool scenario_given) {
  const std::string config_path = a.config.empty() ? shippedConfigPath("sim_robot.yaml") : a.config;
  const SkidvioConfig config = loadConfigFile(config_path);
  sim::SimulatorOptions options;
  std::uint64_t seed = a.seed;
  if (!a.scenario_file.empty()) {
    YAML::Node doc = loadYamlFile(a.scenario_file, "scenario");
    ConfigReader root(doc, a.scenario_file);
    std::string file_seed;
    if (root.read("seed", file_seed) && !seed_given) {
      try {
        std::size_t used = 0;
        seed = std::stoull(file_seed, &used);
        if (used != file_seed.size()) throw std::invalid_argument("trailing text");
      } catch (const std::exception&) {
        throw root.error("seed", "expected a non-negative integer");
      }
    }
    if (scenario_given && root.has("scenario")) {
      std::string named;
      root.read("scenario", named);
      if (named != a.scenario)
        throw root.error("scenario", "'" + named + "' differs from --scenario " + a.scenario);
    }
    options = sim::readSimulatorOptions(root, a.scenario);
    root.finish();
  } else {
    try {
      options = sim::builtinScenario(a.scenario);
    } catch (const std::invalid_argument& e) {
      throw InputError("--scenario", e.what());
    }
  }
  const std::filesystem::path out(a.out);
  if (std::filesystem::exists(out) && !std::filesystem::is_empty(out) && !a.force)
    throw InputError(out.string(), "output folder exists and is not empty (use --force to overwrite)");

  const auto start = std::chrono::steady_clock::now();
  std::cerr << "simulate: scenario " << options.scenario << ", seed " << seed << ", robot " << config_path << "\n";
  const sim::SimulatedData data = sim::simulate(config.robot, options, seed, [](double t) {
    if (t < 0) {
      std::cerr << "simulate: camera tracks...\n";
    } else {
      std::cerr << "simulate: " << std::fixed << std::setprecision(0) << t << " s\r" << std::flush;
    }
  });
  std::cerr << "simulate: writing " << out.string() << "\n";
  sim::writeSimulatedDataset(data, out);
  sim::writeSimulationConfig(config, options, seed, out);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const sim::SimulationSummary& s = data.summary;
  std::string terrains;
  for (const std::string& t : s.terrains) terrains += (terrains.empty() ? "" : ", ") + t;
  std::cout << std::fixed << std::setprecision(2) << "dataset      " << out.string() << "\n"
            << "scenario     " << options.scenario << " (seed " << seed << ")\n"
            << "duration     " << s.duration_s << " s\n"
            << "distance     " << s.distance_m << " m\n"
            << "end - start  " << s.end_position_error_m << " m, " << s.end_yaw_error_rad * 180.0 / M_PI
            << " deg\n"
            << "max slope    " << s.max_slope_rad * 180.0 / M_PI << " deg\n"
            << "terrains     " << terrains << "\n"
            << "slip events  " << s.slip_events << "\n"
            << "imu          " << data.imu.size() << " samples\n"
            << "wheels       " << data.wheels.size() << " samples\n"
            << "camera       " << data.frames.size() << " frames, " << s.observations << " observations, "
            << s.tracks << " tracks, " << s.landmarks << " landmarks\n"
            << "groundtruth  " << data.groundtruth.size() << " poses, gps " << data.gps.size() << "\n"
            << "took         " << wall << " s\n";
  return 0;
}

}  // namespace

void addSimulateCommand(CLI::App& app, Commands& commands) {
  CLI::App* sub = app.add_subcommand("simulate", "Write a simulated dataset with ground truth (docs/simulator.md)");
  auto args = std::make_shared<SimulateArgs>();
  args->scenario = "short";
  std::string names;
  for (const std::string& n : sim::scenarioNames()) names += (names.empty() ? "" : ", ") + n;
  CLI::Option* scenario = sub->add_option("--scenario", args->scenario, "built-in scenario: " + names);
  CLI::Option* seed = sub->add_option("--seed", args->seed, "random seed (same seed, same bytes)");
  sub->add_option("--out", args->out, "output dataset folder")->required();
  sub->add_option("--config", args->config, "robot config (default config/sim_robot.yaml)");
  sub->add_option("--scenario-file", args->scenario_file,
                  "YAML with simulator options over the scenario (e.g. a dataset's simulator.yaml)");
  sub->add_flag("--force", args->force, "write into a non-empty output folder");
  commands.push_back({sub, [args, seed, scenario]() {
                        return runSimulate(*args, seed->count() > 0, scenario->count() > 0);
                      }});
}

}  // namespace skidvio::cli
