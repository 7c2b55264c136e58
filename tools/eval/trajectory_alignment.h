#pragma once
/// Association and alignment of an estimated trajectory with ground truth,
/// as evo does it (`evo_ape tum gt est -a` = SE(3) Umeyama without scale),
/// plus the 4-DoF position+yaw alignment that suits VIO (gravity makes roll
/// and pitch observable, so only yaw and position are free).
#include <vector>

#include "core/sensor_data.h"

namespace skidvio {

/// Pairs of (estimate, truth) poses at matching times.
struct AssociatedPoses {
  std::vector<TimeNs> t_ns;
  std::vector<Pose> est;
  std::vector<Pose> gt;
};

/// Nearest-timestamp association (evo `associate_trajectories`): each
/// estimate pose is paired with the truth pose nearest in time, when it is
/// within max_diff_s. Both inputs sorted by time.
AssociatedPoses associateByTime(const std::vector<StampedPose>& est, const std::vector<StampedPose>& gt,
                                double max_diff_s = 0.01);

enum class Alignment {
  kNone,    ///< compare as they are (both trajectories in the same G by construction)
  kSe3,     ///< rotation + translation minimizing the position error (Umeyama, no scale)
  kPosYaw,  ///< yaw + translation only
};

/// The transform T_gt_est applied to the estimate (x_gt ~ T * x_est) that
/// minimizes the sum of squared position errors under `alignment`.
/// Needs at least 2 pairs for kPosYaw and 3 for kSe3 (identity otherwise).
Pose alignTrajectory(const AssociatedPoses& poses, Alignment alignment);

}  // namespace skidvio
