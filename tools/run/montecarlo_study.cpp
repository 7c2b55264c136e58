#include "tools/run/montecarlo_study.h"

#include <chrono>
#include <fstream>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "core/config_file.h"
#include "core/error.h"
#include "tools/run/parallel_jobs.h"
#include "tools/run/thread_cpu_clock.h"
#include "tools/run/xi_init_offset.h"
#include "tools/sim/dataset_export.h"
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
  const std::filesystem::path data_root = options.out / "data", runs_root = options.out / "runs";
  std::filesystem::create_directories(options.out);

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
          const sim::SimulatedData data = sim::simulate(robot.robot, scenario, seed);
          sim::writeSimulatedDataset(data, dataset);
          sim::writeSimulationConfig(robot, scenario, seed, dataset);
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

  study.summaries = summarizeStudy(study.runs, options.variants);
  std::string variant_list, override_list;
  for (const std::string& v : options.variants) variant_list += (variant_list.empty() ? "" : ", ") + v;
  for (const std::string& o : options.overrides) override_list += (override_list.empty() ? "`" : ", `") + o + "`";
  const std::uint64_t last_seed = options.first_seed + static_cast<std::uint64_t>(options.seeds) - 1;
  std::vector<std::string> notes = {
      "Scenario `" + options.scenario + "`, seeds " + std::to_string(options.first_seed) + ".." +
          std::to_string(last_seed) + " (" + std::to_string(options.seeds) + "), variants " + variant_list + ".",
      "Robot (simulation): `" + options.robot_config + "`; runs: " +
          (options.run_config.empty() ? std::string("each dataset's config.yaml") : "`" + options.run_config + "`") +
          (override_list.empty() ? "" : " with " + override_list) +
          (options.xi_init_offset.isZero()
               ? std::string()
               : ", xi prior mean offset by " + offsetText(options.xi_init_offset) + " (`--xi-init-offset`)") +
          ".",
      "Per-run numbers: montecarlo.csv; metrics described in docs/studies.md."};
  if (study.failed() > 0) notes.push_back("**" + std::to_string(study.failed()) + " runs failed** (see montecarlo.csv).");
  study.markdown = studyMarkdown("Monte-Carlo study: " + options.scenario + ", " + std::to_string(options.seeds) +
                                     " seeds",
                                 notes, study.summaries);
  study.csv_path = options.out / "montecarlo.csv";
  study.markdown_path = options.out / "montecarlo.md";
  writeFile(study.csv_path, studyCsv(options.scenario, study.runs));
  writeFile(study.markdown_path, study.markdown);
  return study;
}

}  // namespace skidvio
