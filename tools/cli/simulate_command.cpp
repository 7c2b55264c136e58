// skidvio simulate --scenario NAME --seed N --out DIR [--config robot.yaml]
// [--scenario-file scenario.yaml] [--robot-draw] [--force] [--render
// [--render-every N] [--render-threads N]]: write a simulated dataset folder
// with ground truth, optionally with rendered camera images and a robot drawn
// from the seed (docs/simulator.md). Progress on stderr, a summary on stdout.
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/config_file.h"
#include "core/error.h"
#include "tools/cli/commands.h"
#include "tools/cli/default_paths.h"
#include "tools/sim/dataset_export.h"
#include "tools/sim/image_export.h"
#include "tools/sim/scenario_file.h"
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
  bool robot_draw = false;
  bool render = false;
  int render_every = 1;
  int render_threads = 2;
};

int runSimulate(const SimulateArgs& a, bool seed_given, bool scenario_given) {
  const std::string config_path = a.config.empty() ? shippedConfigPath("sim_robot.yaml") : a.config;
  const SkidvioConfig base = loadConfigFile(config_path);
  sim::SimulatorOptions options;
  std::uint64_t seed = a.seed;
  if (!a.scenario_file.empty()) {
    // A seed given on the command line wins over the file's.
    const sim::ScenarioFile file = sim::loadScenarioFile(a.scenario_file, a.scenario, scenario_given, true);
    options = file.options;
    if (file.seed && !seed_given) seed = *file.seed;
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
  // --robot-draw: the simulator gets the drawn (true) robot, config.yaml the estimator's view of it.
  std::optional<sim::DrawnRobot> drawn;
  RobotConfig robot = base.robot;
  SkidvioConfig config = base;
  if (a.robot_draw) {
    drawn = sim::drawRobot(seed);
    robot = sim::simulatedRobot(base.robot, *drawn);
    config = sim::estimatorConfig(base, *drawn);
    options = sim::applyDrawnRobot(options, *drawn);
  }

  const auto start = std::chrono::steady_clock::now();
  std::cerr << "simulate: scenario " << options.scenario << ", seed " << seed << ", robot " << config_path
            << (drawn ? " (drawn from the seed)" : "") << "\n";
  const sim::SimulatedData data = sim::simulate(robot, options, seed, [](double t) {
    if (t < 0) {
      std::cerr << "simulate: camera tracks...\n";
    } else {
      std::cerr << "simulate: " << std::fixed << std::setprecision(0) << t << " s\r" << std::flush;
    }
  });
  std::cerr << "simulate: writing " << out.string() << "\n";
  sim::writeSimulatedDataset(data, out);
  sim::writeSimulationConfig(config, options, seed, out);
  if (drawn) sim::writeDrawnRobot(base.robot, *drawn, out);
  std::optional<sim::ImageExportStats> rendered;
  if (a.render) {
    sim::ImageExportOptions export_options;
    export_options.every = a.render_every;
    export_options.threads = a.render_threads;
    std::cerr << "simulate: rendering " << (data.frames.size() + a.render_every - 1) / a.render_every
              << " images with " << a.render_threads << " thread(s)\n";
    rendered = sim::writeSimulationImages(data, robot, out, export_options, [](std::size_t done, std::size_t total) {
      std::cerr << "simulate: rendered " << done << "/" << total << "\r" << std::flush;
    });
    std::cerr << "\n";
  }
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
            << "groundtruth  " << data.groundtruth.size() << " poses, gps " << data.gps.size() << "\n";
  if (drawn)
    std::cout << std::setprecision(3) << "robot        drawn: IMU noise x" << drawn->imu_noise_factor << " at "
              << drawn->imu_rate_hz << " Hz, wheels " << drawn->wheel_rate_hz << " Hz smoothed "
              << drawn->wheel_smoothing_s << " s, f " << drawn->focal_px << " px, track width x"
              << drawn->track_width_error << ", alpha x" << drawn->alpha_scale << " (truth/robot.yaml)\n"
              << std::setprecision(2);
  if (rendered) {
    const double n = static_cast<double>(std::max<std::size_t>(rendered->images, 1));
    std::cout << "images       " << rendered->images << " PNG, " << std::setprecision(1)
              << static_cast<double>(rendered->bytes) / 1e6 << " MB (" << std::setprecision(0)
              << static_cast<double>(rendered->bytes) / n / 1e3 << " kB each), render " << std::setprecision(1)
              << 1e3 * rendered->render_cpu_s / n << " ms + encode " << 1e3 * rendered->encode_cpu_s / n
              << " ms per image (per worker)\n"
              << std::setprecision(2);
  }
  std::cout << "took         " << wall << " s\n";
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
  CLI::Option* seed =
      sub->add_option("--seed", args->seed, "random seed (same seed, same bytes)")->check(digitsOnly());
  sub->add_option("--out", args->out, "output dataset folder")->required();
  sub->add_option("--config", args->config, "robot config (default config/sim_robot.yaml)");
  sub->add_option("--scenario-file", args->scenario_file,
                  "YAML with simulator options over the scenario (e.g. a dataset's simulator.yaml)");
  sub->add_flag("--robot-draw", args->robot_draw,
                "draw the robot from the seed: IMU grade and rate, wheel rate and smoothing, camera, a wrong nominal "
                "track width in config.yaml (docs/simulator.md \"Drawn robots\")");
  sub->add_flag("--force", args->force, "write into a non-empty output folder");
  sub->add_flag("--render", args->render, "also render camera images: cam0/data.csv and cam0/data/<ns>.png");
  sub->add_option("--render-every", args->render_every, "render every N-th camera frame (default 1)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--render-threads", args->render_threads, "rendering threads, 1 or 2 (default 2)")
      ->check(CLI::Range(1, 2));
  commands.push_back({sub, [args, seed, scenario]() {
                        return runSimulate(*args, seed->count() > 0, scenario->count() > 0);
                      }});
}

}  // namespace skidvio::cli
