#pragma once
/// Average NEES of an estimated trajectory that carries per-keyframe pose
/// covariances (core/pose_cov_file.h), against ground truth in the same
/// frame G (docs/evaluation.md "NEES"). No alignment: the covariance is in
/// G and includes the unobservable yaw and position drift.
#include <vector>

#include "core/pose_cov_file.h"
#include "tools/eval/trajectory_metrics.h"

namespace skidvio {

struct TrajectoryNees {
  int count = 0;             ///< keyframes with a covariance, an estimate pose and a truth pose
  int skipped_no_pose = 0;   ///< covariance rows without an estimate pose within max_diff_s or truth around them
  int skipped_singular = 0;  ///< covariance not positive definite
  /// Statistics of the per-keyframe NEES (mean is the average NEES; rmse unused).
  ErrorStatistics position;     ///< expect 3
  ErrorStatistics orientation;  ///< expect 3
  ErrorStatistics pose;         ///< 6-DoF with cross terms, expect 6
};

/// For each covariance row: the estimate pose nearest in time (within
/// max_diff_s; the run writes both at the keyframe stamps), the truth
/// interpolated at that stamp (samples at most gt_max_gap_s apart), and
/// poseNees. All inputs sorted by time.
TrajectoryNees trajectoryNees(const std::vector<StampedPose>& estimate,
                              const std::vector<StampedPoseCovariance>& covariances,
                              const std::vector<StampedPose>& groundtruth, double max_diff_s = 0.01,
                              double gt_max_gap_s = 0.1);

}  // namespace skidvio
