#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <sstream>

#include "tools/run/study_statistics.h"

using namespace skidvio;

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

/// A run whose only numbers are the drift norm and the position NEES.
StudyRun run(std::uint64_t seed, const std::string& variant, double drift_m, double nees_position) {
  StudyRun r;
  r.seed = seed;
  r.variant = variant;
  r.values.assign(studyMetrics().size(), kNaN);
  r.values[studyMetricIndex("drift_norm_m")] = drift_m;
  r.values[studyMetricIndex("nees_position")] = nees_position;
  return r;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

}  // namespace

TEST_CASE("summary statistics: mean, median, sample std, min and max, NaN skipped", "[study]") {
  const SummaryStatistics even = summaryStatistics({4.0, 1.0, kNaN, 3.0, 2.0});
  CHECK(even.count == 4);
  CHECK(even.mean == Approx(2.5));
  CHECK(even.median == Approx(2.5));
  CHECK(even.std == Approx(std::sqrt(5.0 / 3.0)));  // sum of squares 5, n - 1 = 3
  CHECK(even.min == 1.0);
  CHECK(even.max == 4.0);

  const SummaryStatistics odd = summaryStatistics({3.0, -1.0, 10.0});
  CHECK(odd.median == 3.0);
  CHECK(odd.mean == Approx(4.0));
  CHECK(odd.std == Approx(std::sqrt((1.0 + 25.0 + 36.0) / 2.0)));
  CHECK(odd.min == -1.0);
  CHECK(odd.max == 10.0);

  const SummaryStatistics one = summaryStatistics({7.5});
  CHECK(one.std == 0.0);
  CHECK(one.median == 7.5);
  CHECK(one.min == 7.5);

  const SummaryStatistics none = summaryStatistics({kNaN, kNaN});
  CHECK(none.count == 0);
  CHECK(std::isnan(none.mean));
  CHECK(std::isnan(none.min));
  CHECK(std::isnan(none.max));
}

TEST_CASE("a study summary per variant, with the drift ratio to the first variant", "[study]") {
  const std::vector<StudyRun> runs = {
      run(1, "xi", 0.2, 2.0),       run(1, "ordinary", 1.0, 9.0), run(2, "xi", 0.4, 4.0),
      run(2, "ordinary", 2.0, 7.0), run(3, "xi", 0.3, 3.0),
      failedStudyRun(3, "ordinary", "diverged"),
  };
  const std::vector<VariantSummary> s = summarizeStudy(runs, {"xi", "ordinary", "no-camera"});
  REQUIRE(s.size() == 3);
  const std::size_t drift = studyMetricIndex("drift_norm_m"), nees = studyMetricIndex("nees_position");

  CHECK(s[0].variant == "xi");
  CHECK(s[0].runs == 3);
  CHECK(s[0].failed == 0);
  CHECK(s[0].metrics[drift].mean == Approx(0.3));
  CHECK(s[0].metrics[drift].median == Approx(0.3));
  CHECK(s[0].metrics[drift].std == Approx(0.1));
  CHECK(s[0].metrics[drift].min == Approx(0.2));
  CHECK(s[0].metrics[drift].max == Approx(0.4));
  CHECK(s[0].metrics[nees].mean == Approx(3.0));
  CHECK(s[0].drift_ratio_to_first == Approx(1.0));
  CHECK(s[0].metrics[studyMetricIndex("cpu_s")].count == 0);  // never filled in these runs

  CHECK(s[1].runs == 2);
  CHECK(s[1].failed == 1);  // the failed seed is not averaged in
  CHECK(s[1].metrics[drift].mean == Approx(1.5));
  CHECK(s[1].metrics[drift].max == Approx(2.0));
  CHECK(s[1].metrics[nees].median == Approx(8.0));
  CHECK(s[1].drift_ratio_to_first == Approx(5.0));

  CHECK(s[2].runs == 0);  // no runs: no numbers, no ratio
  CHECK(std::isnan(s[2].drift_ratio_to_first));

  const std::string md = studyMarkdown("Study", {"a note"}, s);
  CHECK_THAT(md, Catch::Contains("# Study\n\na note\n"));
  CHECK_THAT(md, Catch::Contains("| ordinary | 2 (1 failed) | 1.5 ± 0.7071 |"));
  CHECK_THAT(md, Catch::Contains("xi 1.000, ordinary 5.000, no-camera -."));
  CHECK_THAT(md, Catch::Contains("| metric | mean | median | std | min | max | n |"));
  CHECK_THAT(md, Catch::Contains("| final drift (m) | 0.3 | 0.3 | 0.1 | 0.2 | 0.4 | 3 |"));
  CHECK_THAT(md, Catch::Contains("## ordinary (2 runs, 1 failed)"));
}

TEST_CASE("the study CSV has one row per run, NaN as empty, errors quoted", "[study]") {
  const std::vector<StudyRun> runs = {run(4, "xi", 0.25, 3.5), failedStudyRun(5, "xi", "bad, \"file\"")};
  const std::vector<std::string> l = lines(studyCsv("short", runs));
  REQUIRE(l.size() == 3);
  CHECK(l[0].rfind("scenario,seed,variant,status,length_m,drift_norm_m,", 0) == 0);
  CHECK(l[0].size() > 4);
  CHECK(std::count(l[0].begin(), l[0].end(), ',') == static_cast<long>(studyMetrics().size()) + 4);
  CHECK(l[1].rfind("short,4,xi,ok,,0.25,", 0) == 0);
  CHECK(std::count(l[1].begin(), l[1].end(), ',') == std::count(l[0].begin(), l[0].end(), ','));
  CHECK(l[2].rfind("short,5,xi,failed,,", 0) == 0);
  CHECK_THAT(l[2], Catch::EndsWith(",\"bad, \"\"file\"\"\""));
}

TEST_CASE("study metrics come from a run's accuracy, absent parts are NaN", "[study]") {
  VariantResult r;
  r.variant = "xi";
  const std::vector<double> empty = studyMetricValues(r, 1.5);
  CHECK(empty[studyMetricIndex("cpu_s")] == 1.5);
  CHECK(std::isnan(empty[studyMetricIndex("drift_norm_m")]));

  RunAccuracy a;
  a.path_length_m = 200.0;
  a.final_drift = Vec3(0.3, -0.4, 1.2);
  a.ate_se3.translation_m.rmse = 0.11;
  a.ate_posyaw.translation_m.rmse = 0.22;
  TrajectoryEvaluation t;
  t.roll_pitch.roll_deg.rmse = 0.5;
  t.roll_pitch.pitch_deg.rmse = 0.6;
  a.report.trajectory = t;
  XiError x;
  x.count = 3;
  x.components[0].abs_error.rmse = 0.01;
  x.components[0].with_sigma = 3;
  x.components[0].mean_normalized_error_sq = 0.5;
  x.components[3].mean_normalized_error_sq = 1.5;  // the others held fixed: 0
  x.fraction_all_inside_3sigma = 0.9;
  x.components[0].fraction_inside_3sigma_after_settle = 0.95;
  x.components[3].fraction_inside_3sigma_after_settle = 0.85;
  x.components[1].fraction_inside_3sigma_after_settle = 0.0;  // held fixed: no envelope, not the worst
  a.report.xi = x;
  r.accuracy = a;
  const std::vector<double> v = studyMetricValues(r, 2.0);
  CHECK(v[studyMetricIndex("drift_norm_m")] == Approx(1.3));
  CHECK(v[studyMetricIndex("drift_percent")] == Approx(0.65));
  CHECK(v[studyMetricIndex("drift_z_m")] == Approx(1.2));
  CHECK(v[studyMetricIndex("drift_z_abs_m")] == Approx(1.2));
  CHECK(v[studyMetricIndex("ate_se3_rmse_m")] == Approx(0.11));
  CHECK(v[studyMetricIndex("ate_posyaw_rmse_m")] == Approx(0.22));
  CHECK(v[studyMetricIndex("roll_rmse_deg")] == Approx(0.5));
  CHECK(v[studyMetricIndex("pitch_rmse_deg")] == Approx(0.6));
  CHECK(std::isnan(v[studyMetricIndex("nees_position")]));  // no covariances
  CHECK(v[studyMetricIndex("xi_nees")] == Approx(1.0));     // mean over the two estimated components
  CHECK(v[studyMetricIndex("xi_rmse_X_v_m")] == Approx(0.01));
  CHECK(v[studyMetricIndex("xi_inside_3sigma")] == Approx(0.9));
  CHECK(v[studyMetricIndex("xi_settled_inside_X_v")] == Approx(0.95));
  CHECK(v[studyMetricIndex("xi_settled_inside_alpha_l")] == Approx(0.85));
  CHECK(std::isnan(v[studyMetricIndex("xi_settled_inside_Y_l")]));  // held fixed
  CHECK(std::isnan(v[studyMetricIndex("xi_settled_inside_alpha_r")]));
  CHECK(v[studyMetricIndex("xi_settled_inside_worst")] == Approx(0.85));  // min over X_v and alpha_l
  CHECK_THROWS(studyMetricIndex("nope"));

  // An estimated component without keyframes after the settling time: no worst value (not 0, not the others' min).
  a.report.xi->components[3].fraction_inside_3sigma_after_settle.reset();
  r.accuracy = a;
  const std::vector<double> short_run = studyMetricValues(r, 2.0);
  CHECK(short_run[studyMetricIndex("xi_settled_inside_X_v")] == Approx(0.95));
  CHECK(std::isnan(short_run[studyMetricIndex("xi_settled_inside_alpha_l")]));
  CHECK(std::isnan(short_run[studyMetricIndex("xi_settled_inside_worst")]));
}
