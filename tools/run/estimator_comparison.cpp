#include "tools/run/estimator_comparison.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>

namespace skidvio {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string num(double v, const char* format = "%.3g") {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof(buf), format, v);
  return buf;
}

EstimatorNumbers fromValues(const std::vector<double>& v) {
  auto at = [&v](const char* column) { return v[studyMetricIndex(column)]; };
  return {at("ate_posyaw_rmse_m"),
          at("drift_percent"),
          0.5 * (at("xi_rmse_alpha_l") + at("xi_rmse_alpha_r")),
          at("xi_settled_inside_worst"),
          at("keyframe_ms_median"),
          at("keyframe_ms_p99")};
}

}  // namespace

std::vector<std::pair<std::string, std::string>> estimatorPairs(const std::vector<std::string>& variants) {
  std::vector<std::pair<std::string, std::string>> pairs;
  for (const std::string& v : variants)
    for (const std::string& w : variants)
      if (w == "ba-" + v) pairs.emplace_back(v, w);
  return pairs;
}

std::string estimatorComparisonHeader(const std::string& first_column) {
  return "| " + first_column +
         " | ATE pos-yaw (m) filter / BA | ratio | drift % filter / BA | ratio | xi alpha RMSE filter / BA | xi worst "
         "inside 3 sigma after 30 s filter / BA | ms per keyframe filter (median, p99) | BA (median, p99) | BA / filter "
         "time | filter within " +
         num(kMaxFilterAccuracyRatio) + "x at >= " + num(kMinBaCostRatio) +
         "x less time |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
}

std::string estimatorComparisonRow(const std::string& label, const EstimatorNumbers& f, const EstimatorNumbers& b) {
  const double ate_ratio = f.ate_posyaw_m / b.ate_posyaw_m;
  const double drift_ratio = f.drift_percent / b.drift_percent;
  const double cost_ratio = b.ms_median / f.ms_median;
  std::string verdict = "-";
  if (std::isfinite(ate_ratio) && std::isfinite(drift_ratio) && std::isfinite(cost_ratio)) {
    const bool accurate = ate_ratio <= kMaxFilterAccuracyRatio && drift_ratio <= kMaxFilterAccuracyRatio;
    const bool cheap = cost_ratio >= kMinBaCostRatio;
    verdict = accurate && cheap ? "holds" : !accurate && !cheap ? "no (accuracy, time)" : !accurate ? "no (accuracy)" : "no (time)";
  }
  std::ostringstream row;
  row << "| " << label << " | " << num(f.ate_posyaw_m) << " / " << num(b.ate_posyaw_m) << " | " << num(ate_ratio, "%.2f")
      << " | " << num(f.drift_percent) << " / " << num(b.drift_percent) << " | " << num(drift_ratio, "%.2f") << " | "
      << num(f.xi_rmse_alpha) << " / " << num(b.xi_rmse_alpha) << " | " << num(f.xi_inside_worst, "%.2f") << " / "
      << num(b.xi_inside_worst, "%.2f") << " | " << num(f.ms_median) << ", " << num(f.ms_p99) << " | "
      << num(b.ms_median) << ", " << num(b.ms_p99) << " | " << num(cost_ratio, "%.1f") << " | " << verdict << " |\n";
  return row.str();
}

std::string estimatorComparisonMarkdown(const std::vector<VariantSummary>& summaries) {
  std::vector<std::string> names;
  std::map<std::string, const VariantSummary*> by_name;
  for (const VariantSummary& s : summaries) names.push_back(s.variant), by_name[s.variant] = &s;
  const auto pairs = estimatorPairs(names);
  if (pairs.empty()) return "";
  auto numbers = [](const VariantSummary& s) {
    std::vector<double> means;
    for (const SummaryStatistics& m : s.metrics) means.push_back(m.mean);
    EstimatorNumbers n = fromValues(means);
    n.ms_median = s.metrics[studyMetricIndex("keyframe_ms_median")].median;
    n.ms_p99 = s.metrics[studyMetricIndex("keyframe_ms_p99")].median;
    return n;
  };
  std::ostringstream md;
  md << "\n## Filter and BA (issue 19; means over the seeds, times the medians of the runs')\n\n"
     << estimatorComparisonHeader("variant");
  for (const auto& [filter, ba] : pairs)
    md << estimatorComparisonRow(filter + " / " + ba, numbers(*by_name[filter]), numbers(*by_name[ba]));
  return md.str();
}

std::string estimatorComparisonMarkdown(const std::vector<VariantResult>& results,
                                        const std::vector<std::string>& variants) {
  const auto pairs = estimatorPairs(variants);
  if (pairs.empty()) return "";
  std::vector<std::string> datasets;
  std::map<std::pair<std::string, std::string>, const VariantResult*> cell;
  for (const VariantResult& r : results) {
    if (std::find(datasets.begin(), datasets.end(), r.dataset) == datasets.end()) datasets.push_back(r.dataset);
    cell[{r.dataset, r.variant}] = &r;
  }
  std::ostringstream md;
  md << "\nFilter and BA (issue 19):\n\n" << estimatorComparisonHeader("sequence, variant");
  for (const std::string& d : datasets)
    for (const auto& [filter, ba] : pairs) {
      const auto f = cell.find({d, filter}), b = cell.find({d, ba});
      if (f == cell.end() || b == cell.end()) continue;
      md << estimatorComparisonRow(d + ", " + filter + " / " + ba, fromValues(studyMetricValues(*f->second, kNaN)),
                                   fromValues(studyMetricValues(*b->second, kNaN)));
    }
  return md.str();
}

}  // namespace skidvio
