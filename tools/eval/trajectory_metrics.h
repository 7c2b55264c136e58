#pragma once
/// Accuracy and consistency numbers of an estimated trajectory (issue 8):
/// ATE, final drift, NEES. Units: metres and degrees.
#include <vector>

#include "tools/eval/trajectory_alignment.h"

namespace skidvio {

struct ErrorStatistics {
  double rmse = 0.0, mean = 0.0, median = 0.0, max = 0.0;
  int count = 0;
};

/// Statistics of a list of non-negative errors.
ErrorStatistics errorStatistics(std::vector<double> errors);

struct AbsoluteTrajectoryError {
  ErrorStatistics translation_m;
  ErrorStatistics rotation_deg;
  Pose T_gt_est;  ///< the alignment used
};

/// ATE after alignment: translation |p_gt - T p_est| and rotation angle of
/// R_gt^T (T.R R_est) (evo's APE with `-a` for kSe3, `--pose_relation trans_part`
/// and `angle_deg`).
AbsoluteTrajectoryError absoluteTrajectoryError(const AssociatedPoses& poses, Alignment alignment);

/// Final drift (paper Table "final drift"): the estimate's end-minus-start
/// displacement minus the truth's, i.e. for a closed loop how far the
/// estimate ends from where it started. No alignment (both start in G).
Vec3 finalDrift(const AssociatedPoses& poses);

/// Normalized estimation error squared of a keyframe: error in the filter's
/// convention (R_true = R_est Exp(dtheta), p_true = p_est + dp).
struct PoseNees {
  double position = 0.0;     ///< dp^T P_pp^-1 dp (expect 3 on average)
  double orientation = 0.0;  ///< dtheta^T P_tt^-1 dtheta (expect 3)
  double pose = 0.0;         ///< d^T P^-1 d, d = [dtheta; dp] with the cross terms (expect 6)
};

/// P: covariance of [dtheta; dp] (core/pose.h order) of the estimate.
PoseNees poseNees(const Pose& est, const Mat6& P, const Pose& gt);

/// Path length of a trajectory (m).
double pathLength(const std::vector<Pose>& poses);

}  // namespace skidvio
