// skidvio montecarlo --scenario NAME --seeds N [--first-seed S]
// [--variants xi,ordinary,...] [--robot FILE] [--robots fixed|drawn]
// [--config FILE] [--set key=value]... [--profile NAME]
// [--xi-init-offset dXv,dYl,dYr,dal,dar] [--out DIR] [--jobs N]
// [--keep-datasets]: a seeded multi-run study (docs/studies.md).
// Simulates each seed, runs every variant on it, writes montecarlo.csv (one
// row per run) and montecarlo.md (per-variant statistics over the seeds).
// Progress on stderr; exit 2 when a run failed, naming it.
#include <cstdio>
#include <iostream>
#include <sstream>

#include "tools/cli/commands.h"
#include "tools/cli/default_paths.h"
#include "tools/run/montecarlo_study.h"
#include "tools/run/run_profile.h"
#include "tools/run/xi_init_offset.h"
#include "tools/sim/simulator.h"

namespace skidvio::cli {
namespace {

struct MonteCarloArgs {
  MonteCarloOptions options;
  std::string variants = "xi,ordinary", out;
  std::string robot_config, xi_offset;
  std::string robots = "fixed";
  std::string profile = "default";
};

int runMonteCarlo(MonteCarloArgs a) {
  MonteCarloOptions& o = a.options;
  if (!a.xi_offset.empty()) o.xi_init_offset = parseXiInitOffset(a.xi_offset);
  o.overrides = withProfile(a.profile, o.overrides);
  o.variants.clear();
  std::stringstream list(a.variants);
  for (std::string name; std::getline(list, name, ',');)
    if (!name.empty()) o.variants.push_back(name);
  o.robot_config = a.robot_config.empty() ? shippedConfigPath("sim_robot.yaml") : a.robot_config;
  o.draw_robots = a.robots == "drawn";
  o.out = a.out.empty() ? std::filesystem::path("runs") / ("montecarlo-" + o.scenario) : std::filesystem::path(a.out);

  const MonteCarloStudy study = runMonteCarloStudy(o, [](const MonteCarloProgress& p) {
    if (p.variant.empty()) {
      std::fprintf(stderr, "montecarlo: seed %d/%d (%llu): simulating   [%.0f s]\n", p.seed_index, p.seeds,
                   static_cast<unsigned long long>(p.seed), p.elapsed_s);
    } else {
      std::fprintf(stderr, "montecarlo: seed %d/%d (%llu): %s %s   [%.0f s]\n", p.seed_index, p.seeds,
                   static_cast<unsigned long long>(p.seed), p.variant.c_str(),
                   p.error.empty() ? "done" : ("FAILED: " + p.error).c_str(), p.elapsed_s);
    }
  });
  std::cout << study.markdown << "\ntables: " << study.markdown_path.string() << ", " << study.csv_path.string()
            << "; runs in " << (o.out / "runs").string() << "/<scenario>-<seed>/<variant>/\n";
  if (study.failed() == 0) return 0;
  std::cerr << "montecarlo: " << study.failed() << " of " << study.runs.size() << " runs failed:\n";
  for (const StudyRun& r : study.runs)
    if (r.failed()) std::cerr << "  seed " << r.seed << " / " << r.variant << ": " << r.error << "\n";
  return 2;
}

}  // namespace

void addMonteCarloCommand(CLI::App& app, Commands& commands) {
  auto args = std::make_shared<MonteCarloArgs>();
  CLI::App* sub = app.add_subcommand(
      "montecarlo", "Seeded multi-run study: simulate N seeds, run variants, one summary table (docs/studies.md)");
  std::string names;
  for (const std::string& n : sim::scenarioNames()) names += (names.empty() ? "" : ", ") + n;
  sub->add_option("--scenario", args->options.scenario, "built-in scenario: " + names)->required();
  sub->add_option("--scenario-file", args->options.scenario_file,
                  "YAML with simulator options over the scenario, as simulate --scenario-file (no seed: the "
                  "study's seeds are used)");
  sub->add_option("--seeds", args->options.seeds, "number of seeds")->required()->check(CLI::PositiveNumber);
  sub->add_option("--first-seed", args->options.first_seed, "first seed (default 1)")->check(digitsOnly());
  sub->add_option("--variants", args->variants,
                  "comma-separated: xi, ordinary, ordinary-b, no-manifold, no-wheels, no-camera, no-zupt, and ba-<any "
                  "of them> for the sliding-window BA (default xi,ordinary; the first is the reference of the drift "
                  "ratio; with X and ba-X both, montecarlo.md has the filter-and-BA table)");
  sub->add_option("--robot", args->robot_config, "robot config the simulator uses (default config/sim_robot.yaml)");
  sub->add_option("--robots", args->robots,
                  "fixed: every seed simulates the --robot config (default); drawn: each seed its own robot drawn from "
                  "the seed around it (docs/simulator.md \"Drawn robots\")")
      ->check(CLI::IsMember({"fixed", "drawn"}));
  sub->add_option("--config", args->options.run_config, "config of the runs (default: each dataset's config.yaml)");
  sub->add_option("--set", args->options.overrides,
                  "override a config key of every run, e.g. filter.max_clones=15 (repeatable)");
  sub->add_option("--profile", args->profile,
                  "config profile of every run, under the --set overrides: " + runProfileNames() +
                      " (docs/config.md \"Profiles\")");
  sub->add_option("--xi-init-offset", args->xi_offset,
                  "add dXv,dYl,dYr,dal,dar to the xi prior mean of every run, as run --xi-init-offset");
  sub->add_option("--out", args->out, "study folder (default runs/montecarlo-<scenario>)");
  sub->add_option("--jobs", args->options.jobs, "seeds in parallel (default: the number of cores)");
  sub->add_flag("--keep-datasets", args->options.keep_datasets,
                "keep DIR/data/<scenario>-<seed>/ (default: deleted after its runs)");
  commands.push_back({sub, [args] { return runMonteCarlo(*args); }});
}

}  // namespace skidvio::cli
