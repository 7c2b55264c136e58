#include "tools/run/run_evaluation.h"

#include "core/dataset.h"

namespace skidvio {
namespace {

// Truth xi at t: the last truth sample at or before t.
const StampedXi* xiAt(const std::vector<StampedXi>& truth, TimeNs t) {
  auto it = std::upper_bound(truth.begin(), truth.end(), t, [](TimeNs a, const StampedXi& s) { return a < s.t_ns; });
  if (it == truth.begin()) return nullptr;
  return &*(it - 1);
}

}  // namespace

std::optional<RunAccuracy> evaluateRun(const std::vector<KeyframeRecord>& records, const std::string& dataset_dir) {
  const Dataset dataset(dataset_dir);
  if (!dataset.has(DatasetFile::kGroundtruth) || records.empty()) return std::nullopt;
  const std::vector<StampedPose> gt = dataset.openGroundtruth().readAll();
  std::vector<StampedPose> est;
  for (const KeyframeRecord& r : records) est.push_back({r.t_ns, r.T_G_O});
  const AssociatedPoses pairs = associateByTime(est, gt, 0.01);
  if (pairs.t_ns.empty()) return std::nullopt;

  RunAccuracy acc;
  acc.keyframes_matched = static_cast<int>(pairs.t_ns.size());
  acc.path_length_m = pathLength(pairs.gt);
  acc.ate_posyaw = absoluteTrajectoryError(pairs, Alignment::kPosYaw);
  acc.ate_se3 = absoluteTrajectoryError(pairs, Alignment::kSe3);
  acc.final_drift = finalDrift(pairs);
  std::size_t k = 0;
  for (const KeyframeRecord& r : records) {
    if (k >= pairs.t_ns.size()) break;
    if (r.t_ns != pairs.t_ns[k]) continue;
    const PoseNees n = poseNees(r.T_G_O, r.P_O, pairs.gt[k]);
    acc.nees_position += n.position;
    acc.nees_orientation += n.orientation;
    ++k;
  }
  acc.nees_position /= static_cast<double>(k);
  acc.nees_orientation /= static_cast<double>(k);

  if (dataset.has(DatasetFile::kXiTruth)) {
    const std::vector<StampedXi> truth = dataset.openXiTruth().readAll();
    XiAccuracy x;
    Vec5 sq = Vec5::Zero();
    for (const KeyframeRecord& r : records) {
      const StampedXi* t = xiAt(truth, r.t_ns);
      if (!t) continue;
      const Vec5 err = r.xi - t->xi;
      sq += err.cwiseAbs2();
      for (int i = 0; i < 5; ++i) x.inside_3sigma(i) += std::abs(err(i)) <= 3.0 * r.xi_sigma(i) ? 1.0 : 0.0;
      x.final_error = err;
      ++x.count;
    }
    if (x.count > 0) {
      x.rmse = (sq / x.count).cwiseSqrt();
      x.inside_3sigma /= x.count;
      acc.xi = x;
    }
  }
  return acc;
}

}  // namespace skidvio
