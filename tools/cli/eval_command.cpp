// skidvio eval --est FILE (--dataset DIR | --gt FILE) [--align se3|posyaw|none]
// [--max-diff S] [--segments 10,20,50,100] [--gps FILE] [--xi FILE]
// [--xi-truth FILE] [--xi-settle-s S] [--pose-cov FILE] [--out DIR] [--json]: compare an
// estimated trajectory with ground truth, GPS and the true xi
// (docs/evaluation.md). A summary (or, with --json, the JSON report) on
// stdout; with --out, evaluation.json and evaluation.md in DIR.
// Exit 0 on success, 2 on unusable input (the error names file and line).
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/error.h"
#include "tools/cli/commands.h"
#include "tools/eval/evaluation_inputs.h"
#include "tools/eval/evaluation_report_format.h"

namespace skidvio::cli {
namespace {

struct EvalArgs {
  std::string estimate, dataset, groundtruth, gps, xi, xi_truth, pose_cov, out;
  std::string align = "posyaw";
  double max_diff_s = 0.01;
  double xi_settle_s = kDefaultXiSettleSeconds;
  std::vector<double> segments = defaultRpeSegmentLengths();
  bool json = false;
};

std::optional<std::filesystem::path> given(const std::string& s) {
  if (s.empty()) return std::nullopt;
  return std::filesystem::path(s);
}

void writeText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  out.close();
  if (!out) throw std::runtime_error(path.string() + ": cannot write");
}

int runEval(const EvalArgs& a) {
  EvaluationFiles files;
  files.estimate = a.estimate;
  files.dataset = given(a.dataset);
  files.groundtruth = given(a.groundtruth);
  files.gps = given(a.gps);
  files.xi_estimate = given(a.xi);
  files.xi_truth = given(a.xi_truth);
  files.pose_covariance = given(a.pose_cov);
  // A run folder's xi.csv and pose_cov.csv beside trajectory.tum are used unless given.
  const std::filesystem::path run_dir = std::filesystem::path(a.estimate).parent_path();
  std::error_code ec;
  std::vector<std::string> notes;
  if (!files.xi_estimate && std::filesystem::is_regular_file(run_dir / "xi.csv", ec)) {
    files.xi_estimate = run_dir / "xi.csv";
    notes.push_back("using " + files.xi_estimate->string() + " beside the estimate (override with --xi)");
  }
  if (!files.pose_covariance && std::filesystem::is_regular_file(run_dir / "pose_cov.csv", ec)) {
    files.pose_covariance = run_dir / "pose_cov.csv";
    notes.push_back("using " + files.pose_covariance->string() + " beside the estimate (override with --pose-cov)");
  }

  EvaluationOptions options;
  options.alignment = parseAlignment(a.align);
  options.max_diff_s = a.max_diff_s;
  options.segment_lengths_m = a.segments;
  options.xi_settle_s = a.xi_settle_s;

  const EvaluationInputs inputs = loadEvaluationInputs(files, &notes);
  if (inputs.groundtruth.empty() && inputs.gps.empty()) {
    throw InputError(a.dataset.empty() ? a.estimate : a.dataset,
                     "nothing to compare the estimate with: no ground truth (groundtruth/data.csv or --gt) "
                     "and no GPS (gps0/data.csv or --gps)");
  }
  EvaluationReport report = evaluate(inputs, options);
  report.notes.insert(report.notes.begin(), notes.begin(), notes.end());

  const std::string json = evaluationReportJson(report);
  if (!a.out.empty()) {
    std::filesystem::create_directories(a.out);
    writeText(std::filesystem::path(a.out) / "evaluation.json", json);
    writeText(std::filesystem::path(a.out) / "evaluation.md", evaluationReportMarkdown(report));
  }
  if (a.json) {
    std::cout << json;
  } else {
    std::cout << evaluationReportSummary(report);
    if (!a.out.empty())
      std::cout << "wrote " << (std::filesystem::path(a.out) / "evaluation.json").string() << " and evaluation.md\n";
  }
  return 0;
}

}  // namespace

void addEvalCommand(CLI::App& app, Commands& commands) {
  CLI::App* sub = app.add_subcommand(
      "eval", "Evaluate an estimated trajectory: ATE, RPE, final drift, GPS RMSE, xi error, NEES (docs/evaluation.md)");
  auto a = std::make_shared<EvalArgs>();
  sub->add_option("--est", a->estimate, "estimated trajectory T_G_O, TUM (or ASL groundtruth-style .csv)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--dataset", a->dataset, "dataset folder: uses its groundtruth/data.csv, gps0/data.csv, truth/xi.csv")
      ->check(CLI::ExistingDirectory);
  sub->add_option("--gt", a->groundtruth, "ground truth T_G_O, TUM or ASL .csv (overrides the dataset's)")
      ->check(CLI::ExistingFile);
  sub->add_option("--gps", a->gps, "GPS positions, gps0/data.csv format (overrides the dataset's)")
      ->check(CLI::ExistingFile);
  sub->add_option("--align", a->align,
                  "alignment for ATE and GPS RMSE (posyaw: yaw + translation, the 4 DoF a VIO "
                  "cannot observe; se3: as evo_ape -a)")
      ->check(CLI::IsMember({"se3", "posyaw", "none"}))
      ->capture_default_str();
  sub->add_option("--max-diff", a->max_diff_s, "association tolerance between estimate and truth stamps, s")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("--segments", a->segments, "RPE segment lengths, m, comma separated")
      ->delimiter(',')
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("--xi", a->xi, "estimated xi (xi.csv with sigmas); default: xi.csv beside --est if present")
      ->check(CLI::ExistingFile);
  sub->add_option("--xi-truth", a->xi_truth, "true xi (truth/xi.csv format; overrides the dataset's)")
      ->check(CLI::ExistingFile);
  sub->add_option("--xi-settle-s", a->xi_settle_s,
                  "settling time, s after the first xi keyframe: the share of keyframes inside +-3 sigma is also "
                  "reported over the keyframes after it")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_option("--pose-cov", a->pose_cov,
                  "per-keyframe pose covariance for NEES; default: pose_cov.csv beside --est")
      ->check(CLI::ExistingFile);
  sub->add_option("--out", a->out, "folder to write evaluation.json and evaluation.md into");
  sub->add_flag("--json", a->json, "print the JSON report instead of the summary");
  commands.push_back({sub, [a]() {
                        if (a->dataset.empty() && a->groundtruth.empty() && a->gps.empty()) {
                          throw std::invalid_argument("eval: give --dataset DIR or --gt FILE (or --gps FILE)");
                        }
                        return runEval(*a);
                      }});
}

}  // namespace skidvio::cli
