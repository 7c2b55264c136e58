#pragma once
/// The human-readable report of a run (report.md) and its one-screen summary.
#include <optional>
#include <string>

#include "tools/run/dataset_runner.h"
#include "tools/run/gps_comparison.h"
#include "tools/run/wheel_time_offset.h"
#include "tools/run/run_evaluation.h"

namespace skidvio {

/// Markdown: data, timing (CPU per second of data, per-keyframe cost
/// percentiles, peak memory), counts of dropped and rejected inputs, health
/// events, the accuracy when ground truth exists, and the GPS comparison
/// with the dead-reckoning baselines when the dataset has GPS.
std::string runReportMarkdown(const RunSummary& summary, const std::vector<KeyframeRecord>& records,
                              const std::optional<RunAccuracy>& accuracy, double peak_rss_mb,
                              const std::optional<GpsComparison>& gps = std::nullopt,
                              const std::optional<WheelTimeOffset>& wheel_time_offset = std::nullopt);

/// Peak resident memory of this process, MB (from /proc/self/status; 0 if unknown).
double peakResidentMegabytes();
/// Resident memory of this process now, MB (0 if unknown).
double residentMegabytes();

/// The q-quantile (q in [0, 1], nearest rank) of `values`; 0 when empty.
double percentile(std::vector<double> values, double q);

}  // namespace skidvio
