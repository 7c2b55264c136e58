#include "tools/run/run_evaluation.h"

#include "core/dataset.h"

namespace skidvio {

std::optional<RunAccuracy> evaluateRun(const std::vector<KeyframeRecord>& records, const std::string& dataset_dir) {
  const Dataset dataset(dataset_dir);
  if (!dataset.has(DatasetFile::kGroundtruth) || records.empty()) return std::nullopt;
  EvaluationInputs in;
  in.estimate_name = "run keyframes";
  for (const KeyframeRecord& r : records) {
    in.estimate.push_back({r.t_ns, r.T_G_O});
    in.xi_estimate.push_back({r.t_ns, r.xi, r.xi_sigma});
    in.pose_covariance.push_back({r.t_ns, r.P_O});
  }
  in.xi_estimate_name = in.pose_covariance_name = in.estimate_name;
  in.groundtruth = dataset.openGroundtruth().readAll();
  in.groundtruth_name = dataset.layout().path(DatasetFile::kGroundtruth).string();
  if (dataset.has(DatasetFile::kGps)) {
    in.gps = dataset.openGps().readAll();
    in.gps_name = dataset.layout().path(DatasetFile::kGps).string();
  }
  if (dataset.has(DatasetFile::kXiTruth)) {
    in.xi_truth = dataset.openXiTruth().readAll();
    in.xi_truth_name = dataset.layout().path(DatasetFile::kXiTruth).string();
  }

  RunAccuracy acc;
  acc.report = evaluate(in);
  if (!acc.report.trajectory) return std::nullopt;
  const TrajectoryEvaluation& t = *acc.report.trajectory;
  acc.keyframes_matched = t.associated;
  acc.path_length_m = t.groundtruth_length_m;
  acc.ate_posyaw = t.ate;
  acc.ate_se3 = absoluteTrajectoryError(associateByTime(in.estimate, in.groundtruth, acc.report.options.max_diff_s),
                                        Alignment::kSe3);
  acc.final_drift = t.final_drift;
  if (acc.report.nees) {
    acc.nees_position = acc.report.nees->position.mean;
    acc.nees_orientation = acc.report.nees->orientation.mean;
  }
  if (acc.report.xi) {
    XiAccuracy x;
    x.count = acc.report.xi->count;
    x.settle_s = acc.report.xi->settle_s;
    for (int i = 0; i < XiIndex::kDim; ++i) {
      const XiComponentError& c = acc.report.xi->components[static_cast<std::size_t>(i)];
      x.rmse(i) = c.abs_error.rmse;
      x.inside_3sigma(i) = c.fraction_inside_3sigma;
      if (c.fraction_inside_3sigma_after_settle)
        x.inside_3sigma_after_settle(i) = *c.fraction_inside_3sigma_after_settle;
      x.final_error(i) = c.final_error;
    }
    acc.xi = x;
  }
  return acc;
}

}  // namespace skidvio
