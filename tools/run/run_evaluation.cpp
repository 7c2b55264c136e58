#include "tools/run/run_evaluation.h"

#include <utility>

#include "core/dataset.h"
#include "core/tum_file.h"
#include "tools/eval/samples_around.h"

namespace skidvio {
namespace {

template <typename Stamped>
std::vector<TimeNs> stampsOf(const std::vector<Stamped>& samples) {
  std::vector<TimeNs> t_ns;
  t_ns.reserve(samples.size());
  for (const Stamped& s : samples) t_ns.push_back(s.t_ns);
  return t_ns;
}

/// The truth's samples around `stamps`, the stream read once.
template <typename Reader, typename Sample = typename Reader::Sample>
std::vector<Sample> readAround(Reader reader, std::vector<TimeNs> stamps) {
  SamplesAround<Sample> around(std::move(stamps));
  for (Sample s; reader.next(s);) around.add(s);
  return around.take();
}

}  // namespace

RunEstimate readRunEstimate(const std::filesystem::path& run_dir) {
  RunEstimate e;
  e.poses = TumReader(run_dir / "trajectory.tum").readAll();
  e.xi = XiReader(run_dir / "xi.csv").readAll();
  e.pose_covariance = PoseCovReader(run_dir / "pose_cov.csv").readAll();
  return e;
}

std::optional<RunAccuracy> evaluateRun(RunEstimate estimate, const std::string& dataset_dir) {
  const Dataset dataset(dataset_dir);
  if (!dataset.has(DatasetFile::kGroundtruth) || estimate.poses.empty()) return std::nullopt;
  EvaluationInputs in;
  in.estimate_name = "run keyframes";
  in.xi_estimate_name = in.pose_covariance_name = in.estimate_name;
  {
    // One pass over the ground truth: the poses around the keyframes, and
    // the count and path length of all of them (summed in file order, as
    // pathLength sums them).
    SamplesAround<StampedPose> around(stampsOf(estimate.poses));
    GroundtruthExtent extent;
    GroundtruthReader reader = dataset.openGroundtruth();
    Vec3 previous_p = Vec3::Zero();
    for (StampedPose g; reader.next(g);) {
      if (around.count() > 0) extent.length_m += (g.T.p - previous_p).norm();
      previous_p = g.T.p;
      around.add(g);
    }
    extent.poses = static_cast<int>(around.count());
    in.groundtruth = around.take();
    in.groundtruth_extent = extent;
  }
  in.groundtruth_name = dataset.layout().path(DatasetFile::kGroundtruth).string();
  if (dataset.has(DatasetFile::kGps)) {
    in.gps = dataset.openGps().readAll();  // about 1 Hz: small
    in.gps_name = dataset.layout().path(DatasetFile::kGps).string();
  }
  if (dataset.has(DatasetFile::kXiTruth)) {
    in.xi_truth = readAround(dataset.openXiTruth(), stampsOf(estimate.xi));
    in.xi_truth_name = dataset.layout().path(DatasetFile::kXiTruth).string();
  }
  in.estimate = std::move(estimate.poses);
  in.xi_estimate = std::move(estimate.xi);
  in.pose_covariance = std::move(estimate.pose_covariance);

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
