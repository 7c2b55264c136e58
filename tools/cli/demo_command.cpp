// skidvio demo [--out DIR] [--scenario NAME] [--seed N]: the built-in
// simulated run (README's first command). Simulates a skid-steer robot,
// runs the estimator with xi estimated and with the ordinary
// differential-drive model, prints the paper-style final-drift table and
// says where everything is.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "core/config_file.h"
#include "tools/cli/commands.h"
#include "tools/cli/default_paths.h"
#include "tools/run/dataset_runner.h"
#include "tools/run/run_report.h"
#include "tools/sim/dataset_export.h"
#include "tools/sim/simulator.h"

namespace skidvio::cli {
namespace {

struct DemoArgs {
  std::string out = "runs/demo";
  std::string scenario = "paper-loop";
  std::uint64_t seed = 1;
};

struct VariantResult {
  std::string name;
  std::optional<RunAccuracy> accuracy;
  RunSummary summary;
};

VariantResult runVariant(const std::string& name, KinematicsMode mode, const std::filesystem::path& data,
                         const std::filesystem::path& out) {
  RunConfig config = loadRunConfig((data / "config.yaml").string());
  config.filter.kinematics.mode = mode;
  RunOutputs outputs(out);
  std::ofstream(out / "config_used.yaml") << runConfigToYaml(config);
  RunCallbacks callbacks;
  callbacks.on_keyframe = [&](const KeyframeEstimate& e) { outputs.write(e); };
  VariantResult r;
  r.name = name;
  r.summary = runDataset(data.string(), config, CameraSource::kAuto, callbacks);
  outputs.close();
  r.accuracy = evaluateRun(outputs.records(), data.string());
  std::ofstream(out / "report.md") << runReportMarkdown(r.summary, outputs.records(), r.accuracy,
                                                        peakResidentMegabytes());
  return r;
}

int runDemo(const DemoArgs& a) {
  const std::filesystem::path out(a.out), data = out / "data";
  std::filesystem::remove_all(data);
  const std::string robot_path = shippedConfigPath("sim_robot.yaml");
  const SkidvioConfig robot = loadConfigFile(robot_path);
  const sim::SimulatorOptions options = sim::builtinScenario(a.scenario);
  std::cerr << "demo: simulating '" << a.scenario << "' (seed " << a.seed << ") into " << data.string() << "\n";
  const sim::SimulatedData sim = sim::simulate(robot.robot, options, a.seed);
  sim::writeSimulatedDataset(sim, data);
  sim::writeSimulationConfig(robot, options, a.seed, data);

  std::vector<VariantResult> results;
  for (const auto& [name, mode] : {std::pair<std::string, KinematicsMode>{"xi", KinematicsMode::kXi},
                                   std::pair<std::string, KinematicsMode>{"ordinary", KinematicsMode::kOrdinary}}) {
    std::cerr << "demo: running the estimator, kinematics '" << name << "'\n";
    results.push_back(runVariant(name, mode, data, out / name));
  }

  std::ostringstream table;
  table << std::fixed << std::setprecision(3);
  table << "Final drift on '" << a.scenario << "' (" << std::setprecision(1) << sim.summary.distance_m
        << " m closed loop, seed " << a.seed << "), as the paper's Table 'final drift':\n\n"
        << std::setprecision(3)
        << "| variant | norm (m) | x (m) | y (m) | z (m) | % of length | ATE pos-yaw (m) | NEES pos / rot | CPU (s) |\n"
        << "| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const VariantResult& r : results) {
    if (!r.accuracy) continue;
    const RunAccuracy& acc = *r.accuracy;
    table << "| " << r.name << " | " << acc.final_drift.norm() << " | " << acc.final_drift.x() << " | "
          << acc.final_drift.y() << " | " << acc.final_drift.z() << " | "
          << 100.0 * acc.final_drift.norm() / std::max(acc.path_length_m, 1e-9) << " | "
          << acc.ate_posyaw.translation_m.rmse << " | " << acc.nees_position << " / " << acc.nees_orientation << " | "
          << r.summary.cpu_s << " |\n";
  }
  std::ofstream(out / "drift_table.md") << table.str();
  std::cout << "\n" << table.str() << "\n"
            << "dataset:         " << data.string() << "/\n";
  for (const VariantResult& r : results)
    std::cout << "run '" << r.name << "':" << std::string(9 - r.name.size(), ' ') << (out / r.name).string()
              << "/ (trajectory.tum, xi.csv, timing.csv, report.md)\n";
  std::cout << "table:           " << (out / "drift_table.md").string() << "\n";
  return 0;
}

}  // namespace

void addDemoCommand(CLI::App& app, Commands& commands) {
  auto args = std::make_shared<DemoArgs>();
  CLI::App* sub = app.add_subcommand("demo", "Simulate a skid-steer run, estimate with and without xi, print the drift table");
  sub->add_option("--out", args->out, "output folder (default runs/demo)");
  sub->add_option("--scenario", args->scenario, "simulator scenario (default paper-loop)");
  sub->add_option("--seed", args->seed, "random seed (default 1)");
  commands.push_back({sub, [args] { return runDemo(*args); }});
}

}  // namespace skidvio::cli
