#pragma once
/// A seeded multi-run study (`skidvio montecarlo`, docs/studies.md): for
/// each seed, simulate a built-in scenario into a dataset folder, run every
/// variant on it, delete the dataset (unless kept), and summarize the runs
/// over the seeds (tools/run/study_statistics.h).
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "tools/run/study_statistics.h"
#include "tools/sim/drawn_robot.h"

namespace skidvio {

struct MonteCarloOptions {
  std::string scenario = "short";          ///< built-in simulator scenario (sim::scenarioNames())
  /// Simulator options over the scenario (sim::loadScenarioFile; no `seed`); empty: none.
  std::string scenario_file;
  int seeds = 1;                           ///< number of seeds, >= 1
  std::uint64_t first_seed = 1;            ///< seeds first_seed .. first_seed + seeds - 1
  std::vector<std::string> variants = {"xi", "ordinary"};  ///< builtinVariant names; the first is the reference
  std::string robot_config;                ///< skidvio config the simulator's robot comes from (required)
  /// `--robots drawn`: each seed simulates its own robot drawn from the seed
  /// around robot_config (sim::drawRobot), and its dataset's config.yaml is
  /// the estimator's view of it (sim::estimatorConfig).
  bool draw_robots = false;
  std::string run_config;                  ///< config of the runs; empty: each dataset's config.yaml
  std::vector<std::string> overrides;      ///< "key=value" for every run, applied before the variant's own
  Vec5 xi_init_offset = Vec5::Zero();      ///< added to every run's xi prior mean (`--xi-init-offset`)
  std::filesystem::path out;               ///< study folder
  int jobs = 0;                            ///< seeds in parallel; <= 0: one per core
  bool keep_datasets = false;              ///< keep out/data/<scenario>-<seed>/ after its runs
};

/// A progress event: a seed's simulation started, or one of its runs ended.
struct MonteCarloProgress {
  int seed_index = 0;  ///< 1-based position of the seed in the study
  int seeds = 0;
  std::uint64_t seed = 0;
  std::string variant;  ///< empty: the simulation of this seed starts
  std::string error;    ///< non-empty: this run (or the simulation) failed
  double elapsed_s = 0.0;  ///< wall time since the study started
};

/// What the run report's health row counts (filter/divergence_monitor.h); -1: the run failed.
struct StudyRunHealth {
  long estimate_jumps = -1;
  long divergence_recoveries = -1;
};

struct MonteCarloStudy {
  std::vector<StudyRun> runs;  ///< seed-major, variants in the order given
  std::vector<StudyRunHealth> health;  ///< one per run
  std::vector<sim::DrawnRobot> robots;  ///< with draw_robots: one per seed, in seed order
  std::vector<VariantSummary> summaries;
  std::filesystem::path csv_path, markdown_path;
  std::string markdown;  ///< what montecarlo.md holds
  int failed() const;    ///< runs that failed
};

/// Runs the study and writes out/montecarlo.csv (one row per seed x variant,
/// studyCsv, then the health columns estimate_jumps and divergence_recoveries,
/// then with draw_robots the drawn robot's imu_noise_factor, imu_rate_hz,
/// wheel_rate_hz, wheel_smoothing_s, track_width_error, alpha_scale and camera_clock_offset_s) and
/// out/montecarlo.md (studyMarkdown, with draw_robots a table of the robot and
/// the first variant's numbers per seed); each run's own outputs go
/// to out/runs/<scenario>-<seed>/<variant>/ and the datasets to
/// out/data/<scenario>-<seed>/. Options are checked before anything runs:
/// an unknown scenario or variant, seeds < 1, a config that does not load,
/// an override with an unknown key or an xi_init_offset that makes the xi
/// prior unusable (xiProblem) throw InputError. A failing run (or
/// simulation) does not stop the study: it is a failed StudyRun. Progress is
/// reported through on_progress, one call at a time (from the worker threads).
MonteCarloStudy runMonteCarloStudy(const MonteCarloOptions& options,
                                   const std::function<void(const MonteCarloProgress&)>& on_progress = {});

}  // namespace skidvio
