#include "tools/eval/trajectory_alignment.h"

#include <Eigen/SVD>
#include <cmath>

namespace skidvio {

AssociatedPoses associateByTime(const std::vector<StampedPose>& est, const std::vector<StampedPose>& gt,
                                double max_diff_s) {
  AssociatedPoses out;
  if (gt.empty()) return out;
  const TimeNs max_diff = fromSeconds(max_diff_s);
  std::size_t j = 0;
  for (const StampedPose& e : est) {
    while (j + 1 < gt.size() && gt[j + 1].t_ns <= e.t_ns) ++j;
    // Candidates: gt[j] (at or before, unless e precedes all) and gt[j + 1].
    std::size_t best = j;
    if (j + 1 < gt.size() && std::llabs(gt[j + 1].t_ns - e.t_ns) < std::llabs(gt[j].t_ns - e.t_ns)) best = j + 1;
    if (std::llabs(gt[best].t_ns - e.t_ns) > max_diff) continue;
    out.t_ns.push_back(e.t_ns);
    out.est.push_back(e.T);
    out.gt.push_back(gt[best].T);
  }
  return out;
}

Pose alignTrajectory(const AssociatedPoses& poses, Alignment alignment) {
  const std::size_t n = poses.est.size();
  if (alignment == Alignment::kNone || n < 2 || (alignment == Alignment::kSe3 && n < 3)) return Pose();
  Vec3 mean_est = Vec3::Zero(), mean_gt = Vec3::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    mean_est += poses.est[i].p;
    mean_gt += poses.gt[i].p;
  }
  mean_est /= static_cast<double>(n);
  mean_gt /= static_cast<double>(n);
  Mat3 R = Mat3::Identity();
  if (alignment == Alignment::kSe3) {
    // Umeyama (1991): Sigma = 1/n sum (gt - mean_gt)(est - mean_est)^T = U D V^T,
    // R = U S V^T with S = diag(1, 1, det(U V^T)).
    Mat3 sigma = Mat3::Zero();
    for (std::size_t i = 0; i < n; ++i) sigma += (poses.gt[i].p - mean_gt) * (poses.est[i].p - mean_est).transpose();
    Eigen::JacobiSVD<Mat3> svd(sigma, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Mat3 S = Mat3::Identity();
    if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0) S(2, 2) = -1.0;
    R = svd.matrixU() * S * svd.matrixV().transpose();
  } else {
    // Yaw only: maximize sum of the rotated dot products in the x-y plane.
    double a = 0.0, b = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 e = poses.est[i].p - mean_est, g = poses.gt[i].p - mean_gt;
      a += e.x() * g.x() + e.y() * g.y();
      b += e.x() * g.y() - e.y() * g.x();
    }
    R = Eigen::AngleAxisd(std::atan2(b, a), Vec3::UnitZ()).toRotationMatrix();
  }
  return Pose(R, mean_gt - R * mean_est);
}

}  // namespace skidvio
