#include <catch2/catch.hpp>
#include <cmath>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "tools/eval/evaluation_inputs.h"
#include "tools/eval/evaluation_report_format.h"

using namespace skidvio;

namespace {

/// A 40 m square loop at 0.125 m per pose (exact in binary), 10 Hz, back to the start.
std::vector<StampedPose> squareLoop() {
  std::vector<StampedPose> out;
  const Vec3 corners[5] = {{0, 0, 0}, {10, 0, 0}, {10, 10, 0}, {0, 10, 0}, {0, 0, 0}};
  int k = 0;
  for (int side = 0; side < 4; ++side) {
    const Vec3 dir = (corners[side + 1] - corners[side]) / 10.0;  // unit
    const Mat3 R(Eigen::AngleAxisd(side * M_PI / 2.0, Vec3::UnitZ()));
    for (int i = 0; i < 80; ++i)
      out.push_back({fromSeconds(0.1 * k++), Pose(R, Vec3(corners[side] + 0.125 * i * dir))});
  }
  out.push_back({fromSeconds(0.1 * k), Pose(Mat3::Identity(), Vec3::Zero())});
  return out;
}

EvaluationInputs loopInputs() {
  EvaluationInputs in;
  in.groundtruth = squareLoop();
  in.estimate = in.groundtruth;
  // The estimate drifts linearly in y: 0.5 m at the end.
  for (std::size_t i = 0; i < in.estimate.size(); ++i) {
    in.estimate[i].T.p.y() += 0.5 * static_cast<double>(i) / static_cast<double>(in.estimate.size() - 1);
  }
  for (int s = 0; s <= 32; ++s)
    in.gps.push_back({fromSeconds(s), in.groundtruth[static_cast<std::size_t>(10 * s)].T.p});
  in.estimate_name = "run/trajectory.tum";
  in.groundtruth_name = "ds/groundtruth/data.csv";
  in.gps_name = "ds/gps0/data.csv";
  return in;
}

}  // namespace

TEST_CASE("evaluate gathers ATE, drift, RPE and GPS, the JSON parses and carries the numbers", "[eval]") {
  EvaluationOptions options;
  options.alignment = Alignment::kNone;
  options.segment_lengths_m = {10.0, 20.0, 100.0};
  const EvaluationReport r = evaluate(loopInputs(), options);
  REQUIRE(r.trajectory);
  REQUIRE(r.gps);
  CHECK_FALSE(r.xi);
  CHECK_FALSE(r.nees);
  CHECK(r.trajectory->associated == 321);
  CHECK(r.trajectory->groundtruth_length_m == Approx(40.0));
  CHECK(r.trajectory->final_drift.isApprox(Vec3(0.0, 0.5, 0.0)));
  CHECK(r.estimate_end_minus_start.isApprox(Vec3(0.0, 0.5, 0.0)));
  CHECK(r.trajectory->ate.translation_m.max == Approx(0.5));
  // The drift grows by 0.5 m per 320 poses = 0.125 m per 10 m: 1.25 % on every segment.
  CHECK(r.trajectory->rpe.lengths[0].translation_percent.max == Approx(1.25).epsilon(1e-6));
  CHECK(r.trajectory->rpe.lengths[2].translation_m.count == 0);
  CHECK(r.gps->count == 33);

  const std::string text = evaluationReportJson(r);
  const nlohmann::json j = nlohmann::json::parse(text);
  CHECK(j.at("format").get<std::string>() == "skidvio-eval");
  CHECK(j.at("options").at("alignment").get<std::string>() == "none");
  CHECK(j.at("inputs").at("estimate").get<std::string>() == "run/trajectory.tum");
  CHECK(j.at("inputs").at("xi_truth").is_null());
  CHECK(j.at("ate").at("translation_m").at("rmse").get<double>() == r.trajectory->ate.translation_m.rmse);
  CHECK(j.at("ate").at("associated").get<int>() == 321);
  CHECK(j.at("final_drift_m").at("y").get<double>() == Approx(0.5));
  CHECK(j.at("final_drift_m").at("percent_of_length").get<double>() == Approx(1.25));
  CHECK(j.at("rpe").at("segments").size() == 3);
  CHECK(j.at("rpe").at("segments").at(0).at("length_m").get<double>() == 10.0);
  CHECK(j.at("rpe").at("segments").at(0).at("translation_percent").at("mean").get<double>() ==
        Approx(1.25).epsilon(1e-6));
  CHECK(j.at("gps").at("rmse_m").at("horizontal").get<double>() == r.gps->rmse_horizontal);
  CHECK(j.at("gps").at("count").get<int>() == 33);
  CHECK(j.at("xi").is_null());
  CHECK(j.at("nees").is_null());
  CHECK(j.at("notes").is_array());
  // Round-trip precision: the text holds the shortest exact form of the double.
  CHECK(text.find("\"rmse\"") != std::string::npos);

  const std::string md = evaluationReportMarkdown(r);
  CHECK(md.find("## Absolute trajectory error") != std::string::npos);
  CHECK(md.find("## Relative pose error over distance") != std::string::npos);
  CHECK(md.find("## RMSE against GPS") != std::string::npos);
  CHECK(md.find("| 0.5000 | 0.0000 | 0.5000 | 0.0000 | 1.250 |") != std::string::npos);  // final drift row
  CHECK(evaluationReportSummary(r).find("final drift: 0.5000 m") != std::string::npos);
}

TEST_CASE("evaluate adds xi and NEES parts, and refuses mismatched time bases", "[eval]") {
  EvaluationInputs in = loopInputs();
  StampedXi truth;
  truth.xi << 0.0, 0.3, -0.3, 1.0, 1.0;
  in.xi_truth = {truth};
  for (int i = 0; i < 4; ++i) {
    StampedXi e = truth;
    e.t_ns = fromSeconds(10.0 * i);
    e.xi(0) = 0.05 / (i + 1);
    e.sigma = Vec5::Constant(0.01);
    in.xi_estimate.push_back(e);
  }
  for (std::size_t i = 0; i < in.estimate.size(); i += 50) {
    StampedPoseCovariance c;
    c.t_ns = in.estimate[i].t_ns;
    c.P = Mat6::Identity();
    in.pose_covariance.push_back(c);
  }
  const EvaluationReport r = evaluate(in);
  REQUIRE(r.xi);
  CHECK(r.xi->count == 4);
  CHECK(r.xi->components[XiIndex::X_v].fraction_inside_3sigma == Approx(0.75));  // 0.05, 0.025, 0.0167, 0.0125 vs 0.03
  REQUIRE(r.nees);
  CHECK(r.nees->count == 7);
  const nlohmann::json j = nlohmann::json::parse(evaluationReportJson(r));
  CHECK(j.at("xi").at("components").at("X_v").at("fraction_inside_3sigma").get<double>() == Approx(0.75));
  CHECK(j.at("xi").at("components").at("X_v").at("inside_since_s").get<double>() == Approx(10.0));
  // Settled after the default 30 s: only the keyframe at 30 s, inside.
  CHECK(j.at("xi").at("settle_s").get<double>() == 30.0);
  CHECK(j.at("xi").at("components").at("X_v").at("with_sigma_after_settle").get<int>() == 1);
  CHECK(j.at("xi").at("components").at("X_v").at("fraction_inside_3sigma_after_settle").get<double>() == 1.0);
  CHECK(j.at("nees").at("count").get<int>() == 7);
  CHECK(j.at("nees").at("pose").at("expected").get<double>() == 6.0);

  // A settling time past the last keyframe: no settled fraction (null, "n/a"), the whole-run one unchanged.
  EvaluationOptions late;
  late.xi_settle_s = 40.0;
  const EvaluationReport r_late = evaluate(in, late);
  REQUIRE(r_late.xi);
  CHECK(r_late.xi->settle_s == 40.0);
  const nlohmann::json j_late = nlohmann::json::parse(evaluationReportJson(r_late));
  const nlohmann::json& xv_late = j_late.at("xi").at("components").at("X_v");
  CHECK(xv_late.at("with_sigma_after_settle").get<int>() == 0);
  CHECK(xv_late.at("fraction_inside_3sigma_after_settle").is_null());
  CHECK(xv_late.at("fraction_inside_3sigma").get<double>() == Approx(0.75));
  CHECK_THAT(evaluationReportMarkdown(r_late), Catch::Contains("inside 3 sigma after 40 s (%)") &&
                                                   Catch::Contains("| 75.0 | n/a (0) |"));
  CHECK_THAT(evaluationReportMarkdown(r), Catch::Contains("| 75.0 | 100.0 (1) |"));

  EvaluationInputs shifted = loopInputs();
  for (StampedPose& p : shifted.groundtruth) p.t_ns += fromSeconds(1000.0);
  shifted.gps.clear();
  try {
    evaluate(shifted);
    FAIL("expected an InputError");
  } catch (const InputError& e) {
    CHECK(e.file() == "run/trajectory.tum");
    CHECK(std::string(e.what()).find("check the time bases") != std::string::npos);
  }
  EvaluationInputs empty;
  empty.estimate_name = "x.tum";
  CHECK_THROWS_AS(evaluate(empty), InputError);
}
