#include "tools/eval/evaluation_report_format.h"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

namespace skidvio {
namespace {

using nlohmann::json;

constexpr const char* kXiNames[XiIndex::kDim] = {"X_v", "Y_l", "Y_r", "alpha_l", "alpha_r"};

json nameOrNull(const std::string& s) { return s.empty() ? json(nullptr) : json(s); }

json optionalNumber(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

json stats(const ErrorStatistics& s) {
  return {{"rmse", s.rmse}, {"mean", s.mean}, {"median", s.median}, {"max", s.max}, {"count", s.count}};
}

/// NEES statistics: rmse of a NEES has no meaning.
json neesStats(const ErrorStatistics& s, double expected) {
  return {{"mean", s.mean}, {"median", s.median}, {"max", s.max}, {"expected", expected}};
}

json vec3(const Vec3& v) { return {{"x", v.x()}, {"y", v.y()}, {"z", v.z()}, {"norm", v.norm()}}; }

json poseJson(const Pose& T) {
  const Quat q = T.quat();
  return {{"translation_m", {T.p.x(), T.p.y(), T.p.z()}},
          {"quaternion_wxyz", {q.w(), q.x(), q.y(), q.z()}},
          {"rotation_angle_deg", Log(T.R).norm() * 180.0 / M_PI}};
}

json rpeJson(const RelativePoseError& rpe) {
  json segments = json::array();
  for (const RpeSegments& s : rpe.lengths) {
    segments.push_back({{"length_m", s.length_m},
                        {"count", s.translation_m.count},
                        {"translation_percent", stats(s.translation_percent)},
                        {"rotation_deg_per_m", stats(s.rotation_deg_per_m)},
                        {"translation_m", stats(s.translation_m)},
                        {"rotation_deg", stats(s.rotation_deg)}});
  }
  return {{"segment_count", rpe.segment_count},
          {"translation_percent_mean", rpe.translation_percent_mean},
          {"rotation_deg_per_m_mean", rpe.rotation_deg_per_m_mean},
          {"segments", segments}};
}

json xiJson(const XiError& x) {
  json components = json::object();
  for (int k = 0; k < XiIndex::kDim; ++k) {
    const XiComponentError& c = x.components[static_cast<std::size_t>(k)];
    components[kXiNames[k]] = {{"abs_error", stats(c.abs_error)},
                               {"mean_error", c.mean_error},
                               {"final_error", c.final_error},
                               {"with_sigma", c.with_sigma},
                               {"fraction_inside_3sigma", c.fraction_inside_3sigma},
                               {"with_sigma_after_settle", c.with_sigma_after_settle},
                               {"fraction_inside_3sigma_after_settle",
                                optionalNumber(c.fraction_inside_3sigma_after_settle)},
                               {"inside_since_s", optionalNumber(c.inside_since_s)},
                               {"mean_normalized_error_sq", c.mean_normalized_error_sq}};
  }
  return {{"count", x.count},
          {"skipped", x.skipped},
          {"settle_s", x.settle_s},
          {"fraction_all_inside_3sigma", x.fraction_all_inside_3sigma},
          {"all_inside_since_s", optionalNumber(x.all_inside_since_s)},
          {"components", components}};
}

std::string num(double v, int decimals = 4) {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  return buf;
}

/// Shortest %g form (30, 12.5), for settings in headings.
std::string shortNumber(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%g", v);
  return buf;
}

/// A fraction as a percentage, "n/a" when absent.
std::string percentOrNa(const std::optional<double>& f) { return f ? num(100.0 * *f, 1) : "n/a"; }

std::string sinceText(const std::optional<double>& s) { return s ? num(*s, 2) + " s" : "never"; }

double driftPercent(const TrajectoryEvaluation& t) {
  return t.groundtruth_length_m > 0.0 ? 100.0 * t.final_drift.norm() / t.groundtruth_length_m : 0.0;
}

}  // namespace

std::string evaluationReportJson(const EvaluationReport& r) {
  json j;
  j["format"] = "skidvio-eval";
  j["format_version"] = 1;
  j["inputs"] = {{"estimate", nameOrNull(r.estimate_name)}, {"groundtruth", nameOrNull(r.groundtruth_name)},
                 {"gps", nameOrNull(r.gps_name)},           {"xi_estimate", nameOrNull(r.xi_estimate_name)},
                 {"xi_truth", nameOrNull(r.xi_truth_name)}, {"pose_covariance", nameOrNull(r.pose_covariance_name)}};
  j["options"] = {{"alignment", alignmentName(r.options.alignment)},
                  {"max_diff_s", r.options.max_diff_s},
                  {"segment_lengths_m", r.options.segment_lengths_m}};
  j["estimate"] = {{"poses", r.estimate_poses},
                   {"duration_s", r.estimate_duration_s},
                   {"length_m", r.estimate_length_m},
                   {"end_minus_start_m", vec3(r.estimate_end_minus_start)}};
  if (r.trajectory) {
    const TrajectoryEvaluation& t = *r.trajectory;
    j["ate"] = {{"associated", t.associated},
                {"groundtruth_poses", t.groundtruth_poses},
                {"groundtruth_length_m", t.groundtruth_length_m},
                {"alignment", alignmentName(r.options.alignment)},
                {"T_gt_est", poseJson(t.ate.T_gt_est)},
                {"translation_m", stats(t.ate.translation_m)},
                {"rotation_deg", stats(t.ate.rotation_deg)}};
    json drift = vec3(t.final_drift);
    drift["percent_of_length"] = driftPercent(t);
    j["final_drift_m"] = drift;
    j["rpe"] = rpeJson(t.rpe);
    j["roll_pitch_deg"] = {{"roll", stats(t.roll_pitch.roll_deg)},
                           {"pitch", stats(t.roll_pitch.pitch_deg)},
                           {"tilt", stats(t.roll_pitch.tilt_deg)}};
  } else {
    j["ate"] = nullptr;
    j["final_drift_m"] = nullptr;
    j["rpe"] = nullptr;
    j["roll_pitch_deg"] = nullptr;
  }
  if (r.gps) {
    const GpsError& g = *r.gps;
    j["gps"] = {{"count", g.count},
                {"skipped", g.skipped},
                {"alignment", alignmentName(r.options.alignment)},
                {"T_gps_est", poseJson(g.T_gps_est)},
                {"rmse_m",
                 {{"x", g.rmse_xyz.x()},
                  {"y", g.rmse_xyz.y()},
                  {"z", g.rmse_xyz.z()},
                  {"horizontal", g.rmse_horizontal},
                  {"norm", g.rmse_xyz.norm()}}},
                {"error_m", stats(g.error_m)}};
  } else {
    j["gps"] = nullptr;
  }
  j["xi"] = r.xi ? xiJson(*r.xi) : json(nullptr);
  if (r.nees) {
    const TrajectoryNees& n = *r.nees;
    j["nees"] = {{"count", n.count},
                 {"skipped_no_pose", n.skipped_no_pose},
                 {"skipped_singular", n.skipped_singular},
                 {"position", neesStats(n.position, 3.0)},
                 {"orientation", neesStats(n.orientation, 3.0)},
                 {"pose", neesStats(n.pose, 6.0)}};
  } else {
    j["nees"] = nullptr;
  }
  j["notes"] = r.notes;
  return j.dump(2) + "\n";
}

std::string evaluationReportMarkdown(const EvaluationReport& r) {
  std::ostringstream md;
  md << "# Evaluation of `" << r.estimate_name << "`\n\n";
  md << "| input | file |\n|---|---|\n";
  md << "| estimate | `" << r.estimate_name << "` |\n";
  auto row = [&](const char* what, const std::string& name) {
    md << "| " << what << " | " << (name.empty() ? std::string("(none)") : "`" + name + "`") << " |\n";
  };
  row("ground truth", r.groundtruth_name);
  row("GPS", r.gps_name);
  row("xi estimate", r.xi_estimate_name);
  row("xi truth", r.xi_truth_name);
  row("pose covariance", r.pose_covariance_name);
  md << "\nAlignment `" << alignmentName(r.options.alignment) << "` (ATE and GPS), association tolerance "
     << num(r.options.max_diff_s, 4) << " s. Estimate: " << r.estimate_poses << " poses, "
     << num(r.estimate_duration_s, 2) << " s, " << num(r.estimate_length_m, 2) << " m; end minus start "
     << num(r.estimate_end_minus_start.norm()) << " m.\n";

  if (r.trajectory) {
    const TrajectoryEvaluation& t = *r.trajectory;
    md << "\n## Absolute trajectory error\n\n"
       << t.associated << " of " << r.estimate_poses << " poses associated; ground-truth length "
       << num(t.groundtruth_length_m, 2) << " m.\n\n";
    md << "| | RMSE | mean | median | max |\n|---|---|---|---|---|\n";
    const ErrorStatistics& a = t.ate.translation_m;
    const ErrorStatistics& b = t.ate.rotation_deg;
    md << "| translation (m) | " << num(a.rmse) << " | " << num(a.mean) << " | " << num(a.median) << " | " << num(a.max)
       << " |\n";
    md << "| rotation (deg) | " << num(b.rmse) << " | " << num(b.mean) << " | " << num(b.median) << " | " << num(b.max)
       << " |\n";
    const auto stats_row = [&md](const char* label, const ErrorStatistics& e) {
      md << "| " << label << " | " << num(e.rmse) << " | " << num(e.mean) << " | " << num(e.median) << " | "
         << num(e.max) << " |\n";
    };
    stats_row("roll (deg)", t.roll_pitch.roll_deg);
    stats_row("pitch (deg)", t.roll_pitch.pitch_deg);
    stats_row("tilt (deg)", t.roll_pitch.tilt_deg);
    md << "\nRoll, pitch and tilt (the angle between the true and estimated up direction) need no alignment.\n";
    md << "\n## Final drift (no alignment)\n\n| norm (m) | x (m) | y (m) | z (m) | % of length "
          "|\n|---|---|---|---|---|\n";
    md << "| " << num(t.final_drift.norm()) << " | " << num(t.final_drift.x()) << " | " << num(t.final_drift.y())
       << " | " << num(t.final_drift.z()) << " | " << num(driftPercent(t), 3) << " |\n";
    md << "\n## Relative pose error over distance\n\n";
    md << "| segment (m) | count | trans. mean (%) | trans. RMSE (%) | rot. mean (deg/m) | rot. RMSE (deg/m) | "
          "trans. RMSE (m) |\n|---|---|---|---|---|---|---|\n";
    for (const RpeSegments& s : t.rpe.lengths) {
      md << "| " << num(s.length_m, 0) << " | " << s.translation_m.count << " | " << num(s.translation_percent.mean, 3)
         << " | " << num(s.translation_percent.rmse, 3) << " | " << num(s.rotation_deg_per_m.mean, 5) << " | "
         << num(s.rotation_deg_per_m.rmse, 5) << " | " << num(s.translation_m.rmse) << " |\n";
    }
    md << "| all | " << t.rpe.segment_count << " | " << num(t.rpe.translation_percent_mean, 3) << " | | "
       << num(t.rpe.rotation_deg_per_m_mean, 5) << " | | |\n";
  }
  if (r.gps) {
    const GpsError& g = *r.gps;
    md << "\n## RMSE against GPS\n\n"
       << g.count << " GPS samples (" << g.skipped << " outside the estimate), alignment `"
       << alignmentName(r.options.alignment) << "`.\n\n";
    md << "| horizontal (m) | x (m) | y (m) | z (m) | 3D (m) |\n|---|---|---|---|---|\n";
    md << "| " << num(g.rmse_horizontal) << " | " << num(g.rmse_xyz.x()) << " | " << num(g.rmse_xyz.y()) << " | "
       << num(g.rmse_xyz.z()) << " | " << num(g.rmse_xyz.norm()) << " |\n";
  }
  if (r.xi) {
    const XiError& x = *r.xi;
    md << "\n## Kinematic parameters xi\n\n"
       << x.count << " keyframes; all components inside +-3 sigma: " << num(100.0 * x.fraction_all_inside_3sigma, 1)
       << " % of keyframes, from " << sinceText(x.all_inside_since_s) << " on.\n\n";
    md << "| component | RMSE | mean error | final error | inside 3 sigma (%) | inside 3 sigma after "
       << shortNumber(x.settle_s) << " s (%) | inside since | mean e^2/sigma^2 |\n|---|---|---|---|---|---|---|---|\n";
    for (int k = 0; k < XiIndex::kDim; ++k) {
      const XiComponentError& c = x.components[static_cast<std::size_t>(k)];
      md << "| " << kXiNames[k] << " | " << num(c.abs_error.rmse, 5) << " | " << num(c.mean_error, 5) << " | "
         << num(c.final_error, 5) << " | " << (c.with_sigma ? num(100.0 * c.fraction_inside_3sigma, 1) : "n/a") << " | "
         << percentOrNa(c.fraction_inside_3sigma_after_settle) << " (" << c.with_sigma_after_settle << ") | "
         << sinceText(c.inside_since_s) << " | " << (c.with_sigma ? num(c.mean_normalized_error_sq, 3) : "n/a")
         << " |\n";
    }
  }
  if (r.nees) {
    const TrajectoryNees& n = *r.nees;
    md << "\n## NEES\n\n" << n.count << " keyframes.\n\n| | mean | median | max | expected |\n|---|---|---|---|---|\n";
    md << "| position | " << num(n.position.mean, 3) << " | " << num(n.position.median, 3) << " | "
       << num(n.position.max, 2) << " | 3 |\n";
    md << "| orientation | " << num(n.orientation.mean, 3) << " | " << num(n.orientation.median, 3) << " | "
       << num(n.orientation.max, 2) << " | 3 |\n";
    md << "| pose (6-DoF) | " << num(n.pose.mean, 3) << " | " << num(n.pose.median, 3) << " | " << num(n.pose.max, 2)
       << " | 6 |\n";
  }
  if (!r.notes.empty()) {
    md << "\n## Notes\n\n";
    for (const std::string& note : r.notes) md << "- " << note << "\n";
  }
  return md.str();
}

std::string evaluationReportSummary(const EvaluationReport& r) {
  std::ostringstream out;
  out << "estimate " << r.estimate_name << ": " << r.estimate_poses << " poses, " << num(r.estimate_duration_s, 2)
      << " s, " << num(r.estimate_length_m, 2) << " m, end-start " << num(r.estimate_end_minus_start.norm(), 3)
      << " m\n";
  if (r.trajectory) {
    const TrajectoryEvaluation& t = *r.trajectory;
    out << "ground truth " << r.groundtruth_name << ": " << t.associated << " associated, length "
        << num(t.groundtruth_length_m, 2) << " m\n";
    out << "  ATE (" << alignmentName(r.options.alignment) << "): translation RMSE " << num(t.ate.translation_m.rmse)
        << " m (mean " << num(t.ate.translation_m.mean) << ", median " << num(t.ate.translation_m.median) << ", max "
        << num(t.ate.translation_m.max) << "), rotation RMSE " << num(t.ate.rotation_deg.rmse, 3) << " deg (max "
        << num(t.ate.rotation_deg.max, 3) << ")\n";
    out << "  roll/pitch RMSE " << num(t.roll_pitch.roll_deg.rmse, 3) << " / " << num(t.roll_pitch.pitch_deg.rmse, 3)
        << " deg, tilt RMSE " << num(t.roll_pitch.tilt_deg.rmse, 3) << " deg (no alignment)\n";
    out << "  final drift: " << num(t.final_drift.norm()) << " m (x " << num(t.final_drift.x()) << ", y "
        << num(t.final_drift.y()) << ", z " << num(t.final_drift.z()) << "), " << num(driftPercent(t), 3)
        << " % of length\n";
    for (const RpeSegments& s : t.rpe.lengths) {
      out << "  RPE " << num(s.length_m, 0) << " m: ";
      if (s.translation_m.count == 0) {
        out << "no segment (trajectory too short)\n";
        continue;
      }
      out << num(s.translation_percent.mean, 3) << " % (RMSE " << num(s.translation_percent.rmse, 3) << " %), "
          << num(s.rotation_deg_per_m.mean, 5) << " deg/m over " << s.translation_m.count << " segments\n";
    }
  }
  if (r.gps) {
    out << "GPS " << r.gps_name << ": " << r.gps->count << " samples, RMSE horizontal " << num(r.gps->rmse_horizontal)
        << " m (x " << num(r.gps->rmse_xyz.x()) << ", y " << num(r.gps->rmse_xyz.y()) << ", z "
        << num(r.gps->rmse_xyz.z()) << ")\n";
  }
  if (r.xi) {
    out << "xi vs " << r.xi_truth_name << ": " << r.xi->count << " keyframes, all inside 3 sigma "
        << num(100.0 * r.xi->fraction_all_inside_3sigma, 1) << " %, from " << sinceText(r.xi->all_inside_since_s)
        << " on; RMSE";
    for (int k = 0; k < XiIndex::kDim; ++k) {
      out << " " << kXiNames[k] << " " << num(r.xi->components[static_cast<std::size_t>(k)].abs_error.rmse, 4);
    }
    out << "\n  inside 3 sigma after " << shortNumber(r.xi->settle_s) << " s (%):";
    for (int k = 0; k < XiIndex::kDim; ++k) {
      const XiComponentError& c = r.xi->components[static_cast<std::size_t>(k)];
      out << " " << kXiNames[k] << " " << percentOrNa(c.fraction_inside_3sigma_after_settle);
    }
    out << " (" << r.xi->components[0].with_sigma_after_settle << " keyframes)\n";
  }
  if (r.nees) {
    out << "NEES over " << r.nees->count << " keyframes: position " << num(r.nees->position.mean, 3) << ", orientation "
        << num(r.nees->orientation.mean, 3) << " (expect 3), pose " << num(r.nees->pose.mean, 3) << " (expect 6)\n";
  }
  for (const std::string& note : r.notes) out << "note: " << note << "\n";
  return out.str();
}

}  // namespace skidvio
