#include "tools/run/montecarlo_study.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "core/config_file.h"
#include "core/error.h"
#include "tools/run/folder_lock.h"
#include "tools/run/parallel_jobs.h"
#include "tools/run/thread_cpu_clock.h"
#include "tools/run/xi_init_offset.h"
#include "tools/sim/dataset_export.h"
#include "tools/sim/scenario_file.h"
#include "tools/sim/simulator.h"

namespace skidvio {
namespace {

void writeFile(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) throw InputError(path.string(), "cannot write the file");
}

/// "[0.08, 0.14, -0.1, 0.2, 0.2]"
std::string offsetText(const Vec5& v) {
  std::ostringstream out;
  out << "[";
  for (int i = 0; i < 5; ++i) out << (i ? ", " : "") << v(i);
  out << "]";
  return out.str();
}

std::string number(double v, const char* format = "%.4g") {
  if (!std::isfinite(v)) return "";
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, v);
  return buffer;
}

/// The CSV columns after `error`: the health counts, then with drawn robots what was drawn.
std::string extraCsvHeader(bool drawn) {
  std::string h = ",estimate_jumps,divergence_recoveries";
  if (drawn) h += ",imu_noise_factor,imu_rate_hz,wheel_rate_hz,wheel_smoothing_s,track_width_error,alpha_scale,"
         "camera_clock_offset_s";
  return h;
}

std::string extraCsvFields(const StudyRunHealth& health, const sim::DrawnRobot* robot) {
  std::string f = "," + (health.estimate_jumps >= 0 ? std::to_string(health.estimate_jumps) : std::string()) + "," +
                  (health.divergence_recoveries >= 0 ? std::to_string(health.divergence_recoveries) : std::string());
  if (robot) {
    for (double v : {robot->imu_noise_factor, robot->imu_rate_hz, robot->wheel_rate_hz, robot->wheel_smoothing_s,
                     robot->track_width_error, robot->alpha_scale, robot->camera_clock_offset_s})
      f += "," + number(v, "%.9g");
  }
  return f;
}

/// studyCsv with the extra columns appended to every line (the errors hold no newline, so a line is a row).
std::string studyCsvWithExtras(const MonteCarloStudy& study, const std::string& scenario, std::size_t n_variants,
                               bool drawn) {
  std::istringstream base(studyCsv(scenario, study.runs));
  std::ostringstream out;
  std::string line;
  std::getline(base, line);
  out << line << extraCsvHeader(drawn) << "\n";
  for (std::size_t i = 0; i < study.runs.size() && std::getline(base, line); ++i)
    out << line << extraCsvFields(study.health[i], drawn ? &study.robots[i / n_variants] : nullptr) << "\n";
  return out.str();
}

bool hadHealthEvent(const StudyRunHealth& h) { return h.estimate_jumps > 0 || h.divergence_recoveries > 0; }

/// One line per variant: how many seeds had estimate jumps or divergence recoveries (the run report's health row).
std::vector<std::string> healthNotes(const MonteCarloStudy& study, const std::vector<std::string>& variants) {
  std::vector<std::string> notes;
  for (std::size_t v = 0; v < variants.size(); ++v) {
    int ran = 0, jumps = 0, recoveries = 0, either = 0;
    std::string seeds;
    for (std::size_t i = v; i < study.runs.size(); i += variants.size()) {
      const StudyRunHealth& h = study.health[i];
      if (h.estimate_jumps < 0) continue;
      ++ran;
      jumps += h.estimate_jumps > 0 ? 1 : 0;
      recoveries += h.divergence_recoveries > 0 ? 1 : 0;
      if (hadHealthEvent(h)) {
        ++either;
        seeds += (seeds.empty() ? "" : ", ") + std::to_string(study.runs[i].seed);
      }
    }
    notes.push_back("Health of `" + variants[v] + "`: " + std::to_string(either) + " of " + std::to_string(ran) +
                    " runs had estimate jumps or divergence recoveries (" + std::to_string(jumps) + " with jumps, " +
                    std::to_string(recoveries) + " with recoveries)" + (seeds.empty() ? "" : ": seeds " + seeds) +
                    ".");
  }
  return notes;
}

/// With drawn robots: one row per seed, the robot and the first variant's main numbers.
std::string drawnRobotTable(const MonteCarloStudy& study, const std::string& first_variant, std::size_t n_variants) {
  const std::size_t drift = studyMetricIndex("drift_percent"), settled = studyMetricIndex("xi_settled_inside_worst"),
                    ate = studyMetricIndex("ate_se3_rmse_m");
  std::ostringstream md;
  md << "\n## Drawn robots (numbers of `" << first_variant << "`)\n\n"
     << "| seed | IMU noise x | IMU Hz | wheel Hz | wheel smoothing s | track width x | alpha x | f px | pitch deg | "
        "drift % | ATE SE3 m | xi settled worst | jumps | recoveries |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (std::size_t s = 0; s < study.robots.size(); ++s) {
    const sim::DrawnRobot& r = study.robots[s];
    const StudyRun& run = study.runs[s * n_variants];
    const StudyRunHealth& h = study.health[s * n_variants];
    const auto value = [&](std::size_t m) { return run.failed() ? std::string("failed") : number(run.values[m]); };
    md << "| " << r.seed << " | " << number(r.imu_noise_factor, "%.3g") << " | " << number(r.imu_rate_hz) << " | "
       << number(r.wheel_rate_hz) << " | " << number(r.wheel_smoothing_s, "%.2f") << " | "
       << number(r.track_width_error, "%.3f") << " | " << number(r.alpha_scale, "%.3f") << " | "
       << number(r.focal_px, "%.0f") << " | " << number(r.camera_pitch_down_deg, "%.1f") << " | " << value(drift)
       << " | " << value(ate) << " | " << value(settled) << " | "
       << (h.estimate_jumps >= 0 ? std::to_string(h.estimate_jumps) : "") << " | "
       << (h.divergence_recoveries >= 0 ? std::to_string(h.divergence_recoveries) : "") << " |\n";
  }
  return md.str();
}

}  // namespace

int MonteCarloStudy::failed() const {
  int n = 0;
  for (const StudyRun& r : runs) n += r.failed() ? 1 : 0;
  return n;
}

MonteCarloStudy runMonteCarloStudy(const MonteCarloOptions& options,
                                   const std::function<void(const MonteCarloProgress&)>& on_progress) {
  // Check everything that can be checked before the first simulation.
  if (options.seeds < 1) throw InputError("--seeds", "expected at least 1 seed, got " + std::to_string(options.seeds));
  if (options.variants.empty()) throw InputError("--variants", "no variant given");
  sim::SimulatorOptions scenario;
  try {
    scenario = sim::builtinScenario(options.scenario);
  } catch (const std::invalid_argument& e) {
    throw InputError("--scenario", e.what());
  }
  if (!options.scenario_file.empty())
    scenario = sim::loadScenarioFile(options.scenario_file, options.scenario, true, false).options;
  std::vector<Variant> variants;
  for (const std::string& name : options.variants) {
    Variant v = builtinVariant(name);
    v.overrides.insert(v.overrides.begin(), options.overrides.begin(), options.overrides.end());
    v.xi_init_offset = options.xi_init_offset;
    // Loads (and discards) the run config with these overrides and the offset: a bad key or offset fails now,
    // not after simulating.
    RunConfig config =
        loadRunConfig(options.run_config.empty() ? options.robot_config : options.run_config, v.overrides);
    applyXiInitOffset(v.xi_init_offset, config);
    variants.push_back(v);
  }
  const SkidvioConfig robot = loadConfigFile(options.robot_config);

  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&start] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  std::mutex progress_mutex;
  const auto report = [&](MonteCarloProgress p) {
    if (!on_progress) return;
    p.seeds = options.seeds;
    p.elapsed_s = elapsed();
    std::lock_guard<std::mutex> lock(progress_mutex);
    on_progress(p);
  };

  const std::size_t n_variants = variants.size();
  MonteCarloStudy study;
  study.runs.resize(static_cast<std::size_t>(options.seeds) * n_variants);
  study.health.resize(study.runs.size());
  if (options.draw_robots)
    for (int s = 0; s < options.seeds; ++s) study.robots.push_back(sim::drawRobot(options.first_seed + s));
  const std::filesystem::path data_root = options.out / "data", runs_root = options.out / "runs";
  const FolderLock lock(options.out);  // a second study into the same folder would delete this one's datasets

  // One job per seed (simulate, run each variant, delete): at most `jobs`
  // datasets exist at a time, so the disk stays bounded.
  const std::vector<std::string> seed_errors = runParallel(
      static_cast<std::size_t>(options.seeds), parallelThreads(options.jobs), [&](std::size_t s) {
        const std::uint64_t seed = options.first_seed + s;
        const int seed_index = static_cast<int>(s) + 1;
        const std::string name = options.scenario + "-" + std::to_string(seed);
        const std::filesystem::path dataset = data_root / name;
        for (std::size_t v = 0; v < n_variants; ++v)
          study.runs[s * n_variants + v] = failedStudyRun(seed, variants[v].name, "not run");

        report({seed_index, 0, seed, "", "", 0.0});
        try {
          std::filesystem::remove_all(dataset);
          // A drawn robot: the simulator gets the truth, config.yaml the estimator's (wrong track width) view.
          RobotConfig simulated = robot.robot;
          SkidvioConfig dataset_config = robot;
          sim::SimulatorOptions seed_scenario = scenario;
          if (options.draw_robots) {
            const sim::DrawnRobot& drawn = study.robots[s];
            simulated = sim::simulatedRobot(robot.robot, drawn);
            dataset_config = sim::estimatorConfig(robot, drawn);
            seed_scenario = sim::applyDrawnRobot(scenario, drawn);
          }
          const sim::SimulatedData data = sim::simulate(simulated, seed_scenario, seed);
          sim::writeSimulatedDataset(data, dataset);
          sim::writeSimulationConfig(dataset_config, seed_scenario, seed, dataset);
          if (options.draw_robots) {
            sim::writeDrawnRobot(robot.robot, study.robots[s], dataset);
            // The dataset is deleted after its runs; the study keeps what was drawn.
            std::filesystem::create_directories(runs_root / name);
            writeFile(runs_root / name / "robot.yaml", sim::drawnRobotYaml(robot.robot, study.robots[s]));
          }
        } catch (const std::exception& e) {
          const std::string error = std::string("simulation: ") + e.what();
          for (std::size_t v = 0; v < n_variants; ++v) study.runs[s * n_variants + v].error = error;
          report({seed_index, 0, seed, "(simulation)", error, 0.0});
          if (!options.keep_datasets) std::filesystem::remove_all(dataset);
          return;
        }
        for (std::size_t v = 0; v < n_variants; ++v) {
          StudyRun& run = study.runs[s * n_variants + v];
          try {
            const double cpu0 = threadCpuSeconds();
            const VariantResult r = runVariant(dataset, options.run_config, variants[v], runs_root / name / variants[v].name);
            run.values = studyMetricValues(r, threadCpuSeconds() - cpu0);
            run.error.clear();
            study.health[s * n_variants + v] = {r.summary.counters.estimate_jumps,
                                                r.summary.counters.divergence_recoveries};
          } catch (const std::exception& e) {
            run.error = e.what();
            if (run.error.empty()) run.error = "unknown error";
          }
          report({seed_index, 0, seed, variants[v].name, run.error, 0.0});
        }
        if (!options.keep_datasets) std::filesystem::remove_all(dataset);
      });
  // runParallel catches what the job itself did not (e.g. remove_all failing).
  for (std::size_t s = 0; s < seed_errors.size(); ++s) {
    if (seed_errors[s].empty()) continue;
    for (std::size_t v = 0; v < n_variants; ++v) {
      StudyRun& run = study.runs[s * n_variants + v];
      if (run.error.empty()) run.error = seed_errors[s];
    }
  }
  if (!options.keep_datasets) {
    std::error_code ec;
    if (std::filesystem::is_empty(data_root, ec)) std::filesystem::remove(data_root, ec);
  }

  // One row per run in montecarlo.csv: an error's line breaks become spaces.
  for (StudyRun& r : study.runs)
    for (char& c : r.error)
      if (c == '\n' || c == '\r') c = ' ';
  study.summaries = summarizeStudy(study.runs, options.variants);
  std::string variant_list, override_list;
  for (const std::string& v : options.variants) variant_list += (variant_list.empty() ? "" : ", ") + v;
  for (const std::string& o : options.overrides) override_list += (override_list.empty() ? "`" : ", `") + o + "`";
  const std::uint64_t last_seed = options.first_seed + static_cast<std::uint64_t>(options.seeds) - 1;
  std::vector<std::string> notes = {
      "Scenario `" + options.scenario + "`" +
          (options.scenario_file.empty() ? std::string() : " with `" + options.scenario_file + "` over it") +
          ", seeds " + std::to_string(options.first_seed) + ".." +
          std::to_string(last_seed) + " (" + std::to_string(options.seeds) + "), variants " + variant_list + ".",
      "Robot (simulation): `" + options.robot_config + "`" +
          (options.draw_robots ? std::string(", drawn per seed around it (`--robots drawn`, docs/simulator.md)") : "") +
          "; runs: " +
          (options.run_config.empty() ? std::string("each dataset's config.yaml") : "`" + options.run_config + "`") +
          (override_list.empty() ? "" : " with " + override_list) +
          (options.xi_init_offset.isZero()
               ? std::string()
               : ", xi prior mean offset by " + offsetText(options.xi_init_offset) + " (`--xi-init-offset`)") +
          ".",
      "Per-run numbers: montecarlo.csv; metrics described in docs/studies.md."};
  for (const std::string& n : healthNotes(study, options.variants)) notes.push_back(n);
  if (study.failed() > 0) notes.push_back("**" + std::to_string(study.failed()) + " runs failed** (see montecarlo.csv).");
  study.markdown = studyMarkdown("Monte-Carlo study: " + options.scenario + ", " + std::to_string(options.seeds) +
                                     " seeds",
                                 notes, study.summaries);
  if (options.draw_robots) study.markdown += drawnRobotTable(study, options.variants.front(), n_variants);
  study.csv_path = options.out / "montecarlo.csv";
  study.markdown_path = options.out / "montecarlo.md";
  writeFile(study.csv_path, studyCsvWithExtras(study, options.scenario, n_variants, options.draw_robots));
  writeFile(study.markdown_path, study.markdown);
  return study;
}

}  // namespace skidvio
