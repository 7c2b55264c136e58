#pragma once
/// Relative pose error over distance segments (docs/evaluation.md "RPE"), the
/// KITTI odometry devkit's drift measure (evo: `evo_rpe --delta L -u m`):
/// for each start pose i and segment length L, j is the first later pose
/// whose ground-truth path distance from i is >= L; the error of the segment
/// is E = (T_est_i^-1 T_est_j)^-1 (T_gt_i^-1 T_gt_j), and
///
///   translation drift = 100 |trans(E)| / L   (%)
///   rotation drift    = angle(E) / L          (deg/m)
///
/// Relative poses do not change under a rigid transform of either
/// trajectory, so no alignment is needed (or has any effect).
#include <vector>

#include "tools/eval/trajectory_metrics.h"

namespace skidvio {

/// The paper-style default segment lengths, m.
inline const std::vector<double>& defaultRpeSegmentLengths() {
  static const std::vector<double> kLengths = {10.0, 20.0, 50.0, 100.0};
  return kLengths;
}

/// Errors of all segments of one nominal length.
struct RpeSegments {
  double length_m = 0.0;                 ///< nominal segment length L
  ErrorStatistics translation_percent;   ///< 100 |trans(E)| / L
  ErrorStatistics rotation_deg_per_m;    ///< angle(E) / L
  ErrorStatistics translation_m;         ///< |trans(E)|, m (what evo_rpe prints)
  ErrorStatistics rotation_deg;          ///< angle(E), deg
};

struct RelativePoseError {
  std::vector<RpeSegments> lengths;  ///< one entry per requested length, in order (count 0 if too short)
  int segment_count = 0;             ///< segments of all lengths together
  /// KITTI's headline numbers: mean over every segment of every length.
  double translation_percent_mean = 0.0;
  double rotation_deg_per_m_mean = 0.0;
};

/// RPE of associated poses (estimate and truth at the same times). Path
/// distances are measured along the associated ground-truth positions.
/// Every `start_step`-th pose starts segments (1: all, KITTI uses 10).
/// lengths_m must be > 0.
RelativePoseError relativePoseError(const AssociatedPoses& poses,
                                    const std::vector<double>& lengths_m = defaultRpeSegmentLengths(),
                                    int start_step = 1);

}  // namespace skidvio
