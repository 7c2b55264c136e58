// skidvio run --dataset DIR [--config FILE] [--out DIR] [--set key=value]...
// [--mode xi|ordinary|ordinary-b] [--camera auto|tracks|images|none]
// [--xi-init-offset dXv,dYl,dYr,dal,dar] [--no-manifold] [--imu-rate] [--quiet] [--force]
// [--estimator filter|ba] [--profile default|low-cpu]
// Runs the estimator over a dataset and writes the trajectory, xi, timing,
// the effective config and a report into the output folder (docs/outputs.md).
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <functional>
#include <csignal>
#include <iostream>

#include "core/error.h"
#include "tools/cli/commands.h"
#include "tools/run/run_profile.h"
#include "tools/run/variant_run.h"
#include "tools/run/xi_init_offset.h"

namespace skidvio::cli {
namespace {

struct RunArgs {
  std::string dataset, config, out, mode, camera = "auto", xi_offset, estimator, profile = "default";
  std::vector<std::string> overrides;
  bool quiet = false;
  bool no_manifold = false;
  bool imu_rate = false;
  bool force = false;
};

// Set by SIGINT/SIGTERM: the run stops between samples and writes what it has.
volatile std::sig_atomic_t g_stop_requested = 0;
extern "C" void requestStop(int) { g_stop_requested = 1; }

std::string defaultConfig(const std::string& dataset) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dataset, ec))
    throw InputError(dataset, "expected a dataset folder, got no such folder");
  const std::filesystem::path in_dataset = std::filesystem::path(dataset) / "config.yaml";
  if (std::filesystem::exists(in_dataset)) return in_dataset.string();
  throw InputError(dataset, "no --config given and the dataset has no config.yaml");
}

int run(const RunArgs& a) {
  RunConfig config =
      loadRunConfig(a.config.empty() ? defaultConfig(a.dataset) : a.config, withProfile(a.profile, a.overrides));
  if (!a.mode.empty()) {
    bool found = false;
    for (const auto& [name, mode] : kinematicsModeNames())
      if (name == a.mode) config.filter.kinematics.mode = mode, found = true;
    if (!found) throw InputError("--mode", "expected xi, ordinary or ordinary-b, got '" + a.mode + "'");
  }
  if (a.no_manifold) config.filter.manifold.enabled = false;
  if (!a.estimator.empty()) config.estimator = a.estimator == "ba" ? EstimatorKind::kBa : EstimatorKind::kFilter;
  if (!a.xi_offset.empty()) applyXiInitOffset(parseXiInitOffset(a.xi_offset), config);
  const CameraSource source = a.camera == "tracks" ? CameraSource::kTracks
                              : a.camera == "images" ? CameraSource::kImages
                              : a.camera == "none"   ? CameraSource::kNone
                                                     : CameraSource::kAuto;
  const std::filesystem::path out =
      a.out.empty() ? std::filesystem::path("runs") / datasetName(a.dataset) : std::filesystem::path(a.out);
  // An earlier run's folder is replaced only on request, as simulate and
  // import-bag do: a report beside a failed run must not look like its own.
  std::error_code ec;
  if (std::filesystem::exists(out, ec) && !std::filesystem::is_empty(out, ec) && !a.force)
    throw InputError(out.string(), "output folder exists and is not empty (use --force to replace the earlier run)");
  const bool tty = isatty(fileno(stderr));
  std::function<void(const RunProgress&)> on_progress;
  if (!a.quiet) {
    on_progress = [&](const RunProgress& p) {
      const double speed = p.wall_s > 0 ? p.data_elapsed_s / p.wall_s : 0.0;
      if (tty)
        std::fprintf(stderr, "\r  data %8.1f s   %6.1fx real time   %6ld keyframes", p.data_elapsed_s, speed,
                     p.keyframes);
      else
        std::fprintf(stderr, "  data %.1f s, %.1fx real time, %ld keyframes\n", p.data_elapsed_s, speed, p.keyframes);
    };
  }
  std::signal(SIGINT, requestStop);
  std::signal(SIGTERM, requestStop);
  const VariantResult result = runIntoFolder(a.dataset, config, source, out, on_progress, tty ? 0.2 : 10.0, a.imu_rate,
                                             [] { return g_stop_requested != 0; });
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (tty && !a.quiet) std::fprintf(stderr, "\n");
  if (!a.quiet) std::cout << result.report_markdown;
  std::cout << "outputs in " << out.string() << "/\n";
  if (result.summary.interrupted) {
    std::cerr << "skidvio: interrupted after " << result.summary.data_duration_s
              << " s of data; the outputs are consistent up to there (" << out.string() << "/INTERRUPTED)\n";
    return 130;
  }
  // A run without one keyframe produced nothing to use: say why, exit 1.
  const EstimatorCounters& c = result.summary.counters;
  if (c.keyframes == 0) {
    // The estimator's own reason when it gave one (e.g. no gravity), else the usual cause.
    std::string reason = c.imu_samples < 2 || c.wheel_samples < 2
                             ? "the estimator needs both streams"
                             : "the estimator never initialized: the IMU and wheel streams must overlap by at least "
                               "filter.init_window_s (check their stamps: skidvio check-dataset, skidvio doctor)";
    for (const HealthEvent& e : result.summary.events)
      if (e.what.rfind("not initialized", 0) == 0) reason = e.what;
    std::cerr << "skidvio: error: the run produced no keyframe (" << c.imu_samples << " IMU and " << c.wheel_samples
              << " wheel samples read; " << reason << ")\n";
    return 1;
  }
  return 0;
}

}  // namespace

void addRunCommand(CLI::App& app, Commands& commands) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* sub = app.add_subcommand("run", "Run the estimator over a dataset folder and report (docs/outputs.md)");
  sub->add_option("--dataset", args->dataset, "dataset folder (docs/dataset_format.md)")->required();
  sub->add_option("--config", args->config, "config file (default: the dataset's config.yaml)");
  sub->add_option("--out", args->out, "output folder (default: runs/<dataset name>)");
  sub->add_option("--set", args->overrides, "override a config key, e.g. filter.max_clones=15 (repeatable)");
  sub->add_option("--profile", args->profile,
                  "config profile under the --set overrides: " + runProfileNames() + " (docs/config.md \"Profiles\")");
  sub->add_option("--mode", args->mode, "kinematics: xi (estimated), ordinary (fixed differential drive), ordinary-b");
  sub->add_option("--estimator", args->estimator,
                  "filter (the EKF, default) or ba (the sliding-window bundle adjustment, docs/ba.md); "
                  "overrides the config's `estimator`")
      ->check(CLI::IsMember({"filter", "ba"}));
  sub->add_option("--camera", args->camera, "camera input: auto, tracks, images, none")
      ->check(CLI::IsMember({"auto", "tracks", "images", "none"}));
  sub->add_option("--xi-init-offset", args->xi_offset, "add dXv,dYl,dYr,dal,dar to the xi prior mean");
  sub->add_flag("--no-manifold", args->no_manifold, "turn the ground-manifold constraint off");
  sub->add_flag("--imu-rate", args->imu_rate,
                "also write trajectory_imu.tum: T_G_O at every IMU sample (the filter's prediction between "
                "keyframes, the updated pose at each keyframe); trajectory.tum and the report stay per keyframe");
  sub->add_flag("--quiet", args->quiet, "no progress and no report on the terminal");
  sub->add_flag("--force", args->force, "replace the files of an earlier run in a non-empty --out folder");
  commands.push_back({sub, [args] { return run(*args); }});
}

}  // namespace skidvio::cli
