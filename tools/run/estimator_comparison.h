#pragma once
/// The filter and the BA side by side (issue 19, docs/ba.md): for every
/// variant X run together with ba-X, accuracy (ATE, final drift, xi) and
/// cost (estimator wall time per keyframe, median and p99) of both, their
/// ratios, and whether the project's target holds: the filter's ATE and
/// drift within 1.2x of the BA's at 5x or more less time per keyframe.
#include <string>
#include <vector>

#include "tools/run/study_statistics.h"

namespace skidvio {

/// The target of issue 19.
constexpr double kMaxFilterAccuracyRatio = 1.2;
constexpr double kMinBaCostRatio = 5.0;

/// One side of a pair: the numbers the table shows.
struct EstimatorNumbers {
  double ate_posyaw_m, drift_percent, xi_rmse_alpha, xi_inside_worst, ms_median, ms_p99;
};

/// Filter variant / BA variant name pairs (X, ba-X) found in `variants`, in their order.
std::vector<std::pair<std::string, std::string>> estimatorPairs(const std::vector<std::string>& variants);

/// One Markdown table row: label, both sides' numbers, the ratios and the verdict.
std::string estimatorComparisonRow(const std::string& label, const EstimatorNumbers& filter, const EstimatorNumbers& ba);
/// The table's header (two lines).
std::string estimatorComparisonHeader(const std::string& first_column);

/// The table of a study (means over the seeds; the per-keyframe times are
/// the medians over the seeds of each run's median and p99). Empty when no
/// pair was run.
std::string estimatorComparisonMarkdown(const std::vector<VariantSummary>& summaries);

/// The table of `compare`'s runs, one row per dataset and pair. Empty when no pair was run.
std::string estimatorComparisonMarkdown(const std::vector<VariantResult>& results,
                                        const std::vector<std::string>& variants);

}  // namespace skidvio
