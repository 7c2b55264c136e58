#include "tools/eval/trajectory_nees.h"

#include <Eigen/Cholesky>
#include <algorithm>

#include "tools/eval/trajectory_interpolation.h"

namespace skidvio {
namespace {

/// Estimate pose nearest to t_ns within tol, or null.
const StampedPose* nearest(const std::vector<StampedPose>& trajectory, TimeNs t_ns, TimeNs tol) {
  const auto after = std::lower_bound(trajectory.begin(), trajectory.end(), t_ns,
                                      [](const StampedPose& p, TimeNs t) { return p.t_ns < t; });
  const StampedPose* best = nullptr;
  TimeNs best_diff = tol;
  if (after != trajectory.end() && after->t_ns - t_ns <= best_diff) {
    best = &*after;
    best_diff = after->t_ns - t_ns;
  }
  if (after != trajectory.begin() && t_ns - (after - 1)->t_ns <= best_diff) {
    if (!best || t_ns - (after - 1)->t_ns < best_diff) best = &*(after - 1);
  }
  return best;
}

}  // namespace

TrajectoryNees trajectoryNees(const std::vector<StampedPose>& estimate,
                              const std::vector<StampedPoseCovariance>& covariances,
                              const std::vector<StampedPose>& groundtruth, double max_diff_s, double gt_max_gap_s) {
  TrajectoryNees out;
  std::vector<double> position, orientation, pose;
  const TimeNs tol = fromSeconds(max_diff_s);
  for (const StampedPoseCovariance& c : covariances) {
    const StampedPose* est = nearest(estimate, c.t_ns, tol);
    const std::optional<Pose> gt = est ? interpolatePose(groundtruth, est->t_ns, gt_max_gap_s) : std::nullopt;
    if (!gt) {
      ++out.skipped_no_pose;
      continue;
    }
    if (c.P.llt().info() != Eigen::Success) {
      ++out.skipped_singular;
      continue;
    }
    const PoseNees n = poseNees(est->T, c.P, *gt);
    position.push_back(n.position);
    orientation.push_back(n.orientation);
    pose.push_back(n.pose);
  }
  out.count = static_cast<int>(pose.size());
  out.position = errorStatistics(position);
  out.orientation = errorStatistics(orientation);
  out.pose = errorStatistics(pose);
  return out;
}

}  // namespace skidvio
