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
#include "core/text_file.h"
#include "tools/cli/commands.h"
#include "tools/cli/default_paths.h"
#include "tools/run/variant_run.h"
#include "tools/sim/dataset_export.h"
#include "tools/sim/simulator.h"

namespace skidvio::cli {
namespace {

struct DemoArgs {
  std::string out = "runs/demo";
  std::string scenario = "paper-loop";
  std::uint64_t seed = 1;
};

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
  const std::vector<std::string> names = {"xi", "ordinary"};
  for (const std::string& name : names) {
    std::cerr << "demo: running the estimator, kinematics '" << name << "'\n";
    results.push_back(runVariant(data, "", builtinVariant(name), out / name));
  }

  std::ostringstream table;
  table << std::fixed << std::setprecision(3) << "'" << a.scenario << "', " << std::setprecision(1)
        << sim.summary.distance_m << " m closed loop, seed " << a.seed << ".\n\n"
        << driftTableMarkdown(results, names) << "\n"
        << std::setprecision(3) << "| variant | drift % of length | ATE pos-yaw (m) | NEES pos / rot | CPU (s) |\n"
        << "| --- | --- | --- | --- | --- |\n";
  for (const VariantResult& r : results) {
    if (!r.accuracy) continue;
    const RunAccuracy& acc = *r.accuracy;
    table << "| " << r.variant << " | " << 100.0 * acc.final_drift.norm() / std::max(acc.path_length_m, 1e-9)
          << " | " << acc.ate_posyaw.translation_m.rmse << " | " << acc.nees_position << " / " << acc.nees_orientation
          << " | " << r.summary.cpu_s << " |\n";
  }
  writeTextFile(out / "drift_table.md", table.str());
  std::cout << "\n" << table.str() << "\n"
            << "dataset:         " << data.string() << "/\n";
  for (const VariantResult& r : results)
    std::cout << "run '" << r.variant << "':" << std::string(9 - r.variant.size(), ' ') << r.out_dir.string()
              << "/ (trajectory.tum, xi.csv, pose_cov.csv, timing.csv, report.md, report.json)\n";
  std::cout << "table:           " << (out / "drift_table.md").string() << "\n";

  // Plots are a bonus: a missing script, python or matplotlib never fails the demo.
  const std::string script = shippedScriptPath("plot_run.py");
  if (!script.empty()) {
    const std::string command = "python3 '" + script + "' '" + (out / "xi").string() + "' '" +
                                (out / "ordinary").string() + "' --dataset '" + data.string() + "' --out '" +
                                (out / "plots").string() + "' >/dev/null 2>&1";
    if (std::system(command.c_str()) == 0 && std::filesystem::exists(out / "plots"))
      std::cout << "plots:           " << (out / "plots").string() << "/\n";
  }
  return 0;
}

}  // namespace

void addDemoCommand(CLI::App& app, Commands& commands) {
  auto args = std::make_shared<DemoArgs>();
  CLI::App* sub = app.add_subcommand("demo", "Simulate a skid-steer run, estimate with and without xi, print the drift table");
  sub->add_option("--out", args->out, "output folder (default runs/demo)");
  sub->add_option("--scenario", args->scenario, "simulator scenario (default paper-loop)");
  sub->add_option("--seed", args->seed, "random seed (default 1)")->check(digitsOnly());
  commands.push_back({sub, [args] { return runDemo(*args); }});
}

}  // namespace skidvio::cli
