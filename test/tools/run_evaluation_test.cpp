// The end-of-run evaluation (tools/run/run_evaluation.h) reads the estimate
// back from the run's files and streams the truths: it must say what
// `skidvio eval` says with the whole ground truth in memory, and what the
// keyframes in memory said before (issue 21).
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include "core/config_file.h"
#include "support/simulated_dataset.h"
#include "support/simulated_run.h"
#include "support/temp_dir.h"
#include "tools/eval/evaluation_inputs.h"
#include "tools/eval/evaluation_report_format.h"
#include "tools/run/variant_run.h"

using namespace skidvio;

namespace {

/// The report without its input names (the run calls its estimate "run keyframes").
nlohmann::json numbers(const EvaluationReport& r) {
  nlohmann::json j = nlohmann::json::parse(evaluationReportJson(r));
  j.erase("inputs");
  return j;
}

}  // namespace

TEST_CASE("run evaluation from the files and streamed truths equals the evaluation with the whole truth",
          "[run][memory]") {
  const test::TempDir dir;
  const std::filesystem::path dataset = dir.path() / "data";
  test::writeBuiltinDataset(dataset, "short", 1);
  const std::filesystem::path run = dir.path() / "run";
  // Both runs below with the config's wheel offset, as the in-memory one has no measurement before it.
  const std::vector<std::string> overrides = {"wheels.time_offset_from_data=false"};
  const VariantResult r =
      runIntoFolder(dataset, loadRunConfig((dataset / "config.yaml").string(), overrides), CameraSource::kAuto, run);
  REQUIRE(r.accuracy.has_value());
  REQUIRE(r.accuracy->report.xi.has_value());
  REQUIRE(r.accuracy->report.nees.has_value());

  // `skidvio eval --dataset data --est trajectory.tum --xi xi.csv --pose-cov pose_cov.csv`:
  // every truth read whole.
  EvaluationFiles files;
  files.estimate = run / "trajectory.tum";
  files.dataset = dataset;
  files.xi_estimate = run / "xi.csv";
  files.pose_covariance = run / "pose_cov.csv";
  const EvaluationInputs whole = loadEvaluationInputs(files);
  CHECK(static_cast<int>(whole.groundtruth.size()) > 10 * r.accuracy->report.trajectory->associated);
  CHECK(numbers(r.accuracy->report) == numbers(evaluate(whole)));
  CHECK(r.accuracy->ate_se3.translation_m.rmse ==
        absoluteTrajectoryError(associateByTime(whole.estimate, whole.groundtruth), Alignment::kSe3)
            .translation_m.rmse);

  // The keyframes as the estimator gave them (in memory): the positions are
  // written exactly, the rotations as quaternions, so the rotation metrics
  // move in the last digits; so may position NEES, as pose_cov.csv keeps the
  // upper triangle of a covariance whose two triangles can differ in the last bit.
  const test::SimulatedRun in_memory = test::runDatasetFolder(dataset, overrides);
  REQUIRE(in_memory.accuracy.has_value());
  const RunAccuracy& a = *r.accuracy;
  const RunAccuracy& b = *in_memory.accuracy;
  CHECK(a.keyframes_matched == b.keyframes_matched);
  CHECK(a.path_length_m == b.path_length_m);
  CHECK(a.final_drift == b.final_drift);
  CHECK(a.ate_posyaw.translation_m.rmse == b.ate_posyaw.translation_m.rmse);
  CHECK(a.ate_se3.translation_m.rmse == b.ate_se3.translation_m.rmse);
  CHECK(a.nees_position == Approx(b.nees_position).epsilon(1e-12));
  CHECK(a.xi->rmse == b.xi->rmse);
  CHECK(a.ate_posyaw.rotation_deg.rmse == Approx(b.ate_posyaw.rotation_deg.rmse).epsilon(1e-9));
  CHECK(a.nees_orientation == Approx(b.nees_orientation).epsilon(1e-9));
}
