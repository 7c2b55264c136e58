#pragma once
/// The human-readable report of a run (report.md) and its one-screen summary.
#include <optional>
#include <string>

#include "tools/run/dataset_runner.h"
#include "tools/run/gps_comparison.h"
#include "tools/run/keyframe_cost.h"
#include "tools/run/run_outputs.h"
#include "tools/run/wheel_time_offset.h"
#include "tools/run/run_evaluation.h"

namespace skidvio {

/// Resident memory of the process that ran the dataset, MB: `skidvio run`'s
/// own, or with `compare`, `demo` and `montecarlo` the whole study's (all its
/// runs and datasets in one process).
struct ProcessMemory {
  double end_of_data_mb = 0.0;  ///< VmRSS when the last sample was processed
  double peak_mb = 0.0;         ///< VmHWM when the report is written: over the run and its evaluation
};

/// Markdown: data, timing (CPU per second of data, per-keyframe cost
/// percentiles, memory), counts of dropped and rejected inputs, health
/// events, t_d of the last keyframe when estimated, the accuracy when ground
/// truth exists, and the GPS comparison with the dead-reckoning baselines
/// when the dataset has GPS.
std::string runReportMarkdown(const RunSummary& summary, const KeyframeCost& keyframe_cost,
                              const CameraTimeOffsetEstimate& last_camera_time_offset,
                              const std::optional<RunAccuracy>& accuracy, const ProcessMemory& memory,
                              const std::optional<GpsComparison>& gps = std::nullopt,
                              const std::optional<WheelTimeOffset>& wheel_time_offset = std::nullopt);

/// Peak resident memory of this process, MB (from /proc/self/status; 0 if unknown).
double peakResidentMegabytes();
/// Resident memory of this process now, MB (0 if unknown).
double residentMegabytes();

/// The q-quantile (q in [0, 1], nearest rank) of `values`; 0 when empty.
double percentile(std::vector<double> values, double q);

}  // namespace skidvio
