#include "tools/run/study_statistics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "tools/run/estimator_comparison.h"

namespace skidvio {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// The xi_settled_inside labels say 30 s: the runs use xiError's default settling time.
static_assert(kDefaultXiSettleSeconds == 30.0, "update the xi_settled_inside labels");

/// The columns, in order; studyMetricValues fills them in the same order.
const std::vector<StudyMetric> kMetrics = {
    {"length_m", "path length (m)"},
    {"drift_norm_m", "final drift (m)"},
    {"drift_percent", "final drift (% of length)"},
    {"drift_x_m", "drift x (m)"},
    {"drift_y_m", "drift y (m)"},
    {"drift_z_m", "drift z (m)"},
    {"drift_z_abs_m", "abs drift z (m)"},
    {"ate_se3_rmse_m", "ATE SE3 RMSE (m)"},
    {"ate_posyaw_rmse_m", "ATE pos-yaw RMSE (m)"},
    {"ate_posyaw_rot_rmse_deg", "ATE pos-yaw rotation RMSE (deg)"},
    {"roll_rmse_deg", "roll RMSE (deg)"},
    {"pitch_rmse_deg", "pitch RMSE (deg)"},
    {"tilt_rmse_deg", "tilt RMSE (deg)"},
    {"nees_position", "NEES position (expect 3)"},
    {"nees_orientation", "NEES orientation (expect 3)"},
    {"nees_pose", "NEES pose (expect 6)"},
    {"xi_nees", "xi NEES per estimated component (expect 1)"},
    {"xi_rmse_X_v_m", "xi RMSE X_v (m)"},
    {"xi_rmse_Y_l_m", "xi RMSE Y_l (m)"},
    {"xi_rmse_Y_r_m", "xi RMSE Y_r (m)"},
    {"xi_rmse_alpha_l", "xi RMSE alpha_l"},
    {"xi_rmse_alpha_r", "xi RMSE alpha_r"},
    {"xi_inside_3sigma", "xi all inside 3 sigma (fraction)"},
    {"xi_settled_inside_X_v", "xi inside 3 sigma after 30 s, X_v (fraction)"},
    {"xi_settled_inside_Y_l", "xi inside 3 sigma after 30 s, Y_l (fraction)"},
    {"xi_settled_inside_Y_r", "xi inside 3 sigma after 30 s, Y_r (fraction)"},
    {"xi_settled_inside_alpha_l", "xi inside 3 sigma after 30 s, alpha_l (fraction)"},
    {"xi_settled_inside_alpha_r", "xi inside 3 sigma after 30 s, alpha_r (fraction)"},
    {"xi_settled_inside_worst", "xi worst component inside 3 sigma after 30 s (fraction)"},
    {"ground_offset_m", "ground offset z_O_ground at the end, when estimated (m)"},
    {"keyframes", "keyframes"},
    {"cpu_s", "CPU (s)"},
    {"keyframe_ms_median", "estimator per keyframe, median (ms)"},
    {"keyframe_ms_p99", "estimator per keyframe, p99 (ms)"},
};

std::string number(double v, const char* format = "%.4g") {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof(buf), format, v);
  return buf;
}

std::string csvField(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '"') quoted += '"';
    quoted += c == '\n' ? ' ' : c;
  }
  return quoted + "\"";
}

std::string meanStd(const SummaryStatistics& s) {
  if (s.count == 0) return "-";
  return number(s.mean) + " ± " + number(s.std);
}

}  // namespace

const std::vector<StudyMetric>& studyMetrics() { return kMetrics; }

std::size_t studyMetricIndex(const std::string& column) {
  for (std::size_t i = 0; i < kMetrics.size(); ++i) {
    if (kMetrics[i].column == column) return i;
  }
  throw std::invalid_argument("unknown study metric '" + column + "'");
}

std::vector<double> studyMetricValues(const VariantResult& result, double cpu_s) {
  std::vector<double> v(kMetrics.size(), kNaN);
  auto set = [&v](const char* column, double value) { v[studyMetricIndex(column)] = value; };
  set("cpu_s", cpu_s);
  if (result.summary.ground_offset_sigma_m > 0.0) set("ground_offset_m", result.summary.ground_offset_m);
  if (!result.report_markdown.empty()) {
    set("keyframe_ms_median", result.keyframe_ms_median);
    set("keyframe_ms_p99", result.keyframe_ms_p99);
  }
  if (!result.accuracy) return v;
  const RunAccuracy& a = *result.accuracy;
  set("keyframes", a.keyframes_matched);
  set("length_m", a.path_length_m);
  set("drift_norm_m", a.final_drift.norm());
  if (a.path_length_m > 0.0) set("drift_percent", 100.0 * a.final_drift.norm() / a.path_length_m);
  set("drift_x_m", a.final_drift.x());
  set("drift_y_m", a.final_drift.y());
  set("drift_z_m", a.final_drift.z());
  set("drift_z_abs_m", std::abs(a.final_drift.z()));
  set("ate_se3_rmse_m", a.ate_se3.translation_m.rmse);
  set("ate_posyaw_rmse_m", a.ate_posyaw.translation_m.rmse);
  set("ate_posyaw_rot_rmse_deg", a.ate_posyaw.rotation_deg.rmse);
  if (a.report.trajectory) {
    const RollPitchError& rp = a.report.trajectory->roll_pitch;
    set("roll_rmse_deg", rp.roll_deg.rmse);
    set("pitch_rmse_deg", rp.pitch_deg.rmse);
    set("tilt_rmse_deg", rp.tilt_deg.rmse);
  }
  if (a.report.nees) {
    set("nees_position", a.report.nees->position.mean);
    set("nees_orientation", a.report.nees->orientation.mean);
    set("nees_pose", a.report.nees->pose.mean);
  }
  if (a.report.xi) {
    const XiError& x = *a.report.xi;
    const char* rmse_columns[XiIndex::kDim] = {"xi_rmse_X_v_m", "xi_rmse_Y_l_m", "xi_rmse_Y_r_m", "xi_rmse_alpha_l",
                                               "xi_rmse_alpha_r"};
    const char* settled_columns[XiIndex::kDim] = {"xi_settled_inside_X_v", "xi_settled_inside_Y_l",
                                                  "xi_settled_inside_Y_r", "xi_settled_inside_alpha_l",
                                                  "xi_settled_inside_alpha_r"};
    double nes_sum = 0.0, settled_worst = kNaN;
    int estimated = 0;
    bool settled_all = true;  // every estimated component has keyframes after the settling time
    for (int k = 0; k < XiIndex::kDim; ++k) {
      const XiComponentError& c = x.components[static_cast<std::size_t>(k)];
      set(rmse_columns[k], c.abs_error.rmse);
      // A component held fixed (sigma 0, e.g. mode ordinary) has no normalized error and no envelope.
      if (c.mean_normalized_error_sq > 0.0) {
        nes_sum += c.mean_normalized_error_sq;
        ++estimated;
        if (c.fraction_inside_3sigma_after_settle) {
          set(settled_columns[k], *c.fraction_inside_3sigma_after_settle);
          settled_worst = std::isnan(settled_worst) ? *c.fraction_inside_3sigma_after_settle
                                                    : std::min(settled_worst, *c.fraction_inside_3sigma_after_settle);
        } else {
          settled_all = false;
        }
      }
    }
    if (estimated > 0) set("xi_nees", nes_sum / estimated);
    if (settled_all) set("xi_settled_inside_worst", settled_worst);
    if (x.components[0].with_sigma > 0) set("xi_inside_3sigma", x.fraction_all_inside_3sigma);
  }
  return v;
}

StudyRun failedStudyRun(std::uint64_t seed, const std::string& variant, const std::string& error) {
  StudyRun r;
  r.seed = seed;
  r.variant = variant;
  r.values.assign(kMetrics.size(), kNaN);
  r.error = error.empty() ? "unknown error" : error;
  return r;
}

SummaryStatistics summaryStatistics(const std::vector<double>& values) {
  std::vector<double> finite;
  for (double v : values)
    if (std::isfinite(v)) finite.push_back(v);
  SummaryStatistics s{static_cast<int>(finite.size()), kNaN, kNaN, kNaN, kNaN, kNaN};
  if (finite.empty()) return s;
  const double n = static_cast<double>(finite.size());
  double sum = 0.0;
  for (double v : finite) sum += v;
  s.mean = sum / n;
  double sum_sq = 0.0;
  for (double v : finite) sum_sq += (v - s.mean) * (v - s.mean);
  s.std = finite.size() > 1 ? std::sqrt(sum_sq / (n - 1.0)) : 0.0;
  std::sort(finite.begin(), finite.end());
  const std::size_t mid = finite.size() / 2;
  s.median = finite.size() % 2 ? finite[mid] : 0.5 * (finite[mid - 1] + finite[mid]);
  s.min = finite.front();
  s.max = finite.back();
  return s;
}

std::vector<VariantSummary> summarizeStudy(const std::vector<StudyRun>& runs, const std::vector<std::string>& variants) {
  std::vector<VariantSummary> out;
  const std::size_t drift = studyMetricIndex("drift_norm_m");
  for (const std::string& name : variants) {
    VariantSummary s;
    s.variant = name;
    std::vector<std::vector<double>> columns(kMetrics.size());
    for (const StudyRun& r : runs) {
      if (r.variant != name) continue;
      if (r.failed()) {
        ++s.failed;
        continue;
      }
      ++s.runs;
      for (std::size_t m = 0; m < kMetrics.size() && m < r.values.size(); ++m) columns[m].push_back(r.values[m]);
    }
    for (const std::vector<double>& c : columns) s.metrics.push_back(summaryStatistics(c));
    const double reference = out.empty() ? s.metrics[drift].mean : out.front().metrics[drift].mean;
    const double mine = s.metrics[drift].mean;
    s.drift_ratio_to_first = (std::isfinite(reference) && std::isfinite(mine) && reference > 0.0) ? mine / reference : kNaN;
    out.push_back(s);
  }
  return out;
}

std::string studyCsv(const std::string& scenario, const std::vector<StudyRun>& runs) {
  std::ostringstream out;
  out << "scenario,seed,variant,status";
  for (const StudyMetric& m : kMetrics) out << "," << m.column;
  out << ",error\n";
  for (const StudyRun& r : runs) {
    out << csvField(scenario) << "," << r.seed << "," << csvField(r.variant) << "," << (r.failed() ? "failed" : "ok");
    for (std::size_t m = 0; m < kMetrics.size(); ++m) {
      out << ",";
      if (m < r.values.size() && std::isfinite(r.values[m])) out << number(r.values[m], "%.9g");
    }
    out << "," << csvField(r.error) << "\n";
  }
  return out.str();
}

std::string studyMarkdown(const std::string& title, const std::vector<std::string>& notes,
                          const std::vector<VariantSummary>& summaries) {
  std::ostringstream md;
  md << "# " << title << "\n\n";
  for (const std::string& n : notes) md << n << "\n";
  if (!notes.empty()) md << "\n";
  if (summaries.empty()) return md.str();

  auto stat = [](const VariantSummary& s, const char* column) -> const SummaryStatistics& {
    return s.metrics[studyMetricIndex(column)];
  };
  md << "## Headline (mean ± std over seeds)\n\n"
     << "| variant | runs | final drift (m) | drift % | drift / " << summaries.front().variant
     << " | abs z drift (m) | ATE SE3 (m) | ATE pos-yaw (m) | roll RMSE (deg) | pitch RMSE (deg) | NEES pos | NEES ori "
        "| CPU (s) | ms per keyframe (median, p99) |\n"
     << "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const VariantSummary& s : summaries) {
    md << "| " << s.variant << " | " << s.runs << (s.failed > 0 ? " (" + std::to_string(s.failed) + " failed)" : "")
       << " | " << meanStd(stat(s, "drift_norm_m")) << " | " << meanStd(stat(s, "drift_percent")) << " | "
       << number(s.drift_ratio_to_first, "%.3f") << " | " << meanStd(stat(s, "drift_z_abs_m")) << " | "
       << meanStd(stat(s, "ate_se3_rmse_m")) << " | " << meanStd(stat(s, "ate_posyaw_rmse_m")) << " | "
       << meanStd(stat(s, "roll_rmse_deg")) << " | " << meanStd(stat(s, "pitch_rmse_deg")) << " | "
       << meanStd(stat(s, "nees_position")) << " | " << meanStd(stat(s, "nees_orientation")) << " | "
       << meanStd(stat(s, "cpu_s")) << " | " << number(stat(s, "keyframe_ms_median").median) << ", "
       << number(stat(s, "keyframe_ms_p99").median) << " |\n";
  }
  md << "\nRatio of each variant's mean final drift to " << summaries.front().variant << "'s: ";
  for (std::size_t i = 0; i < summaries.size(); ++i)
    md << (i ? ", " : "") << summaries[i].variant << " " << number(summaries[i].drift_ratio_to_first, "%.3f");
  md << ".\n";

  md << estimatorComparisonMarkdown(summaries);

  for (const VariantSummary& s : summaries) {
    md << "\n## " << s.variant << " (" << s.runs << " runs" << (s.failed ? ", " + std::to_string(s.failed) + " failed" : "")
       << ")\n\n| metric | mean | median | std | min | max | n |\n| --- | --- | --- | --- | --- | --- | --- |\n";
    for (std::size_t m = 0; m < kMetrics.size(); ++m) {
      const SummaryStatistics& st = s.metrics[m];
      md << "| " << kMetrics[m].label << " | " << number(st.mean) << " | " << number(st.median) << " | "
         << number(st.std) << " | " << number(st.min) << " | " << number(st.max) << " | " << st.count << " |\n";
    }
  }
  return md.str();
}

}  // namespace skidvio
