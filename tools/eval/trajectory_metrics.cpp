#include "tools/eval/trajectory_metrics.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

namespace skidvio {

ErrorStatistics errorStatistics(std::vector<double> errors) {
  ErrorStatistics s;
  s.count = static_cast<int>(errors.size());
  if (errors.empty()) return s;
  double sum = 0.0, sum_sq = 0.0;
  for (double e : errors) {
    sum += e;
    sum_sq += e * e;
    s.max = std::max(s.max, e);
  }
  s.mean = sum / s.count;
  s.rmse = std::sqrt(sum_sq / s.count);
  std::sort(errors.begin(), errors.end());
  const std::size_t mid = errors.size() / 2;
  s.median = errors.size() % 2 ? errors[mid] : 0.5 * (errors[mid - 1] + errors[mid]);
  return s;
}

AbsoluteTrajectoryError absoluteTrajectoryError(const AssociatedPoses& poses, Alignment alignment) {
  AbsoluteTrajectoryError ate;
  ate.T_gt_est = alignTrajectory(poses, alignment);
  std::vector<double> trans, rot;
  for (std::size_t i = 0; i < poses.est.size(); ++i) {
    const Pose aligned = ate.T_gt_est * poses.est[i];
    trans.push_back((poses.gt[i].p - aligned.p).norm());
    rot.push_back(Log(Mat3(poses.gt[i].R.transpose() * aligned.R)).norm() * 180.0 / M_PI);
  }
  ate.translation_m = errorStatistics(trans);
  ate.rotation_deg = errorStatistics(rot);
  return ate;
}

Vec3 finalDrift(const AssociatedPoses& poses) {
  if (poses.est.empty()) return Vec3::Zero();
  const Vec3 est = poses.est.back().p - poses.est.front().p;
  const Vec3 gt = poses.gt.back().p - poses.gt.front().p;
  return est - gt;
}

PoseNees poseNees(const Pose& est, const Mat6& P, const Pose& gt) {
  const Vec3 dtheta = Log(Mat3(est.R.transpose() * gt.R));
  const Vec3 dp = gt.p - est.p;
  PoseNees n;
  n.orientation = dtheta.dot(P.block<3, 3>(kPoseRotOffset, kPoseRotOffset).ldlt().solve(dtheta));
  n.position = dp.dot(P.block<3, 3>(kPosePosOffset, kPosePosOffset).ldlt().solve(dp));
  Vec6 d;
  d.segment<3>(kPoseRotOffset) = dtheta;
  d.segment<3>(kPosePosOffset) = dp;
  n.pose = d.dot(P.ldlt().solve(d));
  return n;
}

double pathLength(const std::vector<Pose>& poses) {
  double length = 0.0;
  for (std::size_t i = 1; i < poses.size(); ++i) length += (poses[i].p - poses[i - 1].p).norm();
  return length;
}

}  // namespace skidvio
