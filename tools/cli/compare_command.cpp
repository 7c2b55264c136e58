// skidvio compare --dataset DIR... [--config FILE] [--variants xi,ordinary,...]
// [--out DIR] [--jobs N] [--profile NAME]: runs each variant on each dataset (in parallel on
// the available cores) and prints and writes the paper-style tables
// (Markdown and CSV).
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>

#include "core/text_file.h"
#include "tools/cli/commands.h"
#include "tools/run/estimator_comparison.h"
#include "tools/run/parallel_jobs.h"
#include "tools/run/run_profile.h"
#include "tools/run/variant_run.h"

namespace skidvio::cli {
namespace {

struct CompareArgs {
  std::vector<std::string> datasets;
  std::string config, out = "runs/compare", variants = "xi,ordinary", profile = "default";
  int jobs = 0;
};

int runCompare(const CompareArgs& a) {
  std::vector<Variant> variants;
  std::vector<std::string> names;
  std::stringstream list(a.variants);
  for (std::string name; std::getline(list, name, ',');) {
    variants.push_back(builtinVariant(name));
    variants.back().overrides = withProfile(a.profile, variants.back().overrides);
    names.push_back(name);
  }
  struct Job {
    std::filesystem::path dataset;
    Variant variant;
  };
  std::vector<Job> jobs;
  for (const std::string& d : a.datasets)
    for (const Variant& v : variants) jobs.push_back({d, v});

  std::vector<VariantResult> results(jobs.size());
  std::mutex print;
  const std::vector<std::string> job_errors =
      runParallel(jobs.size(), parallelThreads(a.jobs), [&](std::size_t i) {
        const Job& j = jobs[i];
        const std::filesystem::path out = std::filesystem::path(a.out) / datasetName(j.dataset) / j.variant.name;
        results[i] = runVariant(j.dataset, a.config, j.variant, out);
        std::lock_guard<std::mutex> lock(print);
        std::cerr << "compare: " << datasetName(j.dataset) << " / " << j.variant.name << " done\n";
      });

  int failed = 0;
  std::vector<VariantResult> done;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    if (!job_errors[i].empty()) {
      std::cerr << "compare: error: " << jobs[i].dataset.string() << " / " << jobs[i].variant.name << ": "
                << job_errors[i] << "\n";
      ++failed;
    } else {
      done.push_back(results[i]);
    }
  }
  std::filesystem::create_directories(a.out);
  const std::string table = driftTableMarkdown(done, names) + estimatorComparisonMarkdown(done, names);
  writeTextFile(std::filesystem::path(a.out) / "compare.md", table);
  writeTextFile(std::filesystem::path(a.out) / "compare.csv", resultsCsv(done));
  std::cout << table << "\ntables: " << a.out << "/compare.md, " << a.out << "/compare.csv; runs in " << a.out
            << "/<dataset>/<variant>/\n";
  return failed > 0 ? 2 : 0;
}

}  // namespace

void addCompareCommand(CLI::App& app, Commands& commands) {
  auto args = std::make_shared<CompareArgs>();
  CLI::App* sub = app.add_subcommand("compare", "Run variants on datasets and print the paper-style drift table");
  sub->add_option("--dataset", args->datasets, "dataset folders (repeatable)")->required();
  sub->add_option("--config", args->config, "config file (default: each dataset's config.yaml)");
  sub->add_option("--variants", args->variants,
                  "comma-separated: xi, ordinary, ordinary-b, no-manifold, no-wheels, no-camera, no-zupt, and ba-<any of "
                  "them> for the sliding-window BA (default xi,ordinary)");
  sub->add_option("--out", args->out, "output folder (default runs/compare)");
  sub->add_option("--jobs", args->jobs, "parallel runs (default: the number of cores)");
  sub->add_option("--profile", args->profile,
                  "config profile of every run, under each variant's own overrides: " + runProfileNames() +
                      " (docs/config.md \"Profiles\")");
  commands.push_back({sub, [args] { return runCompare(*args); }});
}

}  // namespace skidvio::cli
