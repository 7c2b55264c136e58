#pragma once
/// One estimator variant (xi, ordinary, ordinary-b, or an ablation given as
/// config overrides) run over one dataset into its own output folder: what
/// `skidvio demo` and `skidvio compare` are made of.
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "tools/run/dataset_runner.h"
#include "tools/run/gps_comparison.h"
#include "tools/run/wheel_time_offset.h"
#include "tools/run/run_evaluation.h"

namespace skidvio {

/// A named variant: a kinematics mode plus config overrides ("key=value").
struct Variant {
  std::string name;
  std::vector<std::string> overrides;
  /// Added to the xi prior mean after loading (applyXiInitOffset), as `run --xi-init-offset`.
  Vec5 xi_init_offset = Vec5::Zero();
};

/// The built-in variants by name: xi, ordinary, ordinary-b, no-manifold,
/// no-wheels (VIO alone), no-camera (wheel-inertial), no-zupt, and the same
/// with the sliding-window BA instead of the filter as ba-xi, ba-ordinary,
/// ba-ordinary-b, ba-no-manifold, ... (`estimator=ba`, docs/ba.md). Throws
/// InputError("--variants", ...) listing them for an unknown name.
Variant builtinVariant(const std::string& name);

/// The name of a dataset folder, also when given with a trailing separator
/// ("runs/data/" -> "data"): output folders and tables are named after it.
std::string datasetName(const std::filesystem::path& dataset);

/// Every file a run may write into its folder (removed before a new run).
inline constexpr const char* kRunOutputFiles[] = {
    "trajectory.tum", "trajectory_imu.tum", "xi.csv",      "pose_cov.csv",        "timing.csv",
    "imu_state.csv",  "config_used.yaml",   "report.md",   "report.json",         "gps_comparison.json",
    "INCOMPLETE",     "INTERRUPTED"};
/// Present while a run is writing its folder; removed when it has finished.
inline constexpr const char* kIncompleteMarker = "INCOMPLETE";
/// Left by a run that was stopped early (its files are consistent, but partial).
inline constexpr const char* kInterruptedMarker = "INTERRUPTED";

struct VariantResult {
  std::string dataset;  ///< folder name
  std::string variant;
  std::filesystem::path out_dir;
  RunSummary summary;
  std::optional<RunAccuracy> accuracy;
  std::optional<GpsComparison> gps;  ///< with gps0: the run and the dead-reckoning baselines
  std::optional<WheelTimeOffset> wheel_time_offset;  ///< what the yaw rates say, beside the config's
  std::string report_markdown;  ///< what report.md holds
  /// Wall time of the estimator per keyframe (KeyframeTiming::total_ms), ms:
  /// the cost the filter and the BA are compared by (docs/ba.md).
  double keyframe_ms_median = 0.0, keyframe_ms_p99 = 0.0;
};

/// Runs `config` over the dataset and writes trajectory.tum, xi.csv,
/// pose_cov.csv, timing.csv, config_used.yaml, report.md and (with ground
/// truth) report.json into out_dir: what `skidvio run` does. With
/// imu_rate_trajectory also trajectory_imu.tum (`run --imu-rate`); the
/// report evaluates the keyframe trajectory either way. The folder holds
/// INCOMPLETE while the run writes it; a run that should_stop ends early
/// leaves INTERRUPTED and a report that says so, its files consistent.
VariantResult runIntoFolder(const std::filesystem::path& dataset, const RunConfig& config, CameraSource source,
                            const std::filesystem::path& out_dir,
                            const std::function<void(const RunProgress&)>& on_progress = {},
                            double progress_interval_s = 1.0, bool imu_rate_trajectory = false,
                            const std::function<bool()>& should_stop = {});

/// runIntoFolder for `variant`, with `config_path` (empty: the dataset's
/// config.yaml), the variant's overrides and its xi_init_offset.
VariantResult runVariant(const std::filesystem::path& dataset, const std::string& config_path, const Variant& variant,
                         const std::filesystem::path& out_dir);

/// The paper's final-drift table (sequence, length, drift norm/x/y/z per
/// variant) and, when GPS exists, its RMSE table, as Markdown.
std::string driftTableMarkdown(const std::vector<VariantResult>& results, const std::vector<std::string>& variants);

/// The same numbers as CSV, one row per (dataset, variant).
std::string resultsCsv(const std::vector<VariantResult>& results);

}  // namespace skidvio
