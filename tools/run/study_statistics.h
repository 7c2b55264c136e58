#pragma once
/// The numbers of a multi-run study (`skidvio montecarlo`, docs/studies.md):
/// one row of metrics per (seed, variant) run, their mean, median, standard
/// deviation, minimum and maximum over the seeds per variant, and the tables (CSV
/// and Markdown) made of them.
#include <cstdint>
#include <string>
#include <vector>

#include "tools/run/variant_run.h"

namespace skidvio {

/// One number of a study row.
struct StudyMetric {
  std::string column;  ///< CSV column name (unit as suffix: _m, _deg, _s)
  std::string label;   ///< for the Markdown tables
};

/// The metrics of a study in CSV column order: path length, final drift
/// (norm, % of length, x, y, z, |z|), ATE (SE(3) and pos-yaw), roll, pitch
/// and tilt RMSE, NEES (position, orientation, pose), xi NEES and xi RMSE
/// per component, xi inside 3 sigma (all components over the run; per
/// component and the worst estimated one after 30 s), keyframes and CPU time. docs/studies.md describes each.
const std::vector<StudyMetric>& studyMetrics();

/// Position of `column` in studyMetrics(); std::invalid_argument if unknown.
std::size_t studyMetricIndex(const std::string& column);

/// One (seed, variant) run of a study.
struct StudyRun {
  std::uint64_t seed = 0;
  std::string variant;
  std::vector<double> values;  ///< in studyMetrics() order; NaN: not available for this run
  std::string error;           ///< non-empty: the run failed (values are then all NaN)
  bool failed() const { return !error.empty(); }
};

/// The numbers of a finished run in studyMetrics() order; NaN where the run
/// lacks the input (no ground truth, no xi truth, no covariance, xi not
/// estimated). cpu_s is the CPU time the caller measured for the run.
std::vector<double> studyMetricValues(const VariantResult& result, double cpu_s);

/// A run that failed: its error and NaN values.
StudyRun failedStudyRun(std::uint64_t seed, const std::string& variant, const std::string& error);

/// Statistics over the seeds of one metric. NaN values (not available) are
/// skipped; with no finite value all five numbers are NaN.
struct SummaryStatistics {
  int count = 0;  ///< finite values used
  double mean, median, std, min, max;  ///< std: sample standard deviation (n - 1), 0 for one value
};
SummaryStatistics summaryStatistics(const std::vector<double>& values);

/// One variant over all seeds.
struct VariantSummary {
  std::string variant;
  int runs = 0;    ///< runs that finished
  int failed = 0;  ///< runs that threw
  std::vector<SummaryStatistics> metrics;  ///< in studyMetrics() order
  /// Mean final drift norm over the mean of the first variant (1 for the
  /// first; NaN when either mean is unavailable or the first is 0).
  double drift_ratio_to_first;
};

/// Per variant, in the order of `variants` (the first is the reference of
/// drift_ratio_to_first), the statistics of its runs.
std::vector<VariantSummary> summarizeStudy(const std::vector<StudyRun>& runs, const std::vector<std::string>& variants);

/// montecarlo.csv: header `scenario,seed,variant,status,<metric columns>,error`,
/// then one row per run in the order given (NaN as an empty field).
std::string studyCsv(const std::string& scenario, const std::vector<StudyRun>& runs);

/// montecarlo.md: `title` and `notes` lines, a headline table (one row per
/// variant: mean +- std of the main numbers and the drift ratio), the ratio
/// of each variant's mean drift to the first's, and per variant a table of
/// mean, median, std, min, max and count of every metric.
std::string studyMarkdown(const std::string& title, const std::vector<std::string>& notes,
                          const std::vector<VariantSummary>& summaries);

}  // namespace skidvio
