#pragma once
/// Roll and pitch error of an estimated trajectory against ground truth
/// (docs/evaluation.md "Roll and pitch"): the two angles gravity makes
/// observable, which the ground manifold (DESIGN section 7) constrains.
/// Units: degrees.
#include "tools/eval/trajectory_alignment.h"
#include "tools/eval/trajectory_metrics.h"

namespace skidvio {

/// Roll and pitch of R_G_O as Z-Y-X Euler angles (R = Rz(yaw) Ry(pitch)
/// Rx(roll), O: x forward, y left, z up), rad. They depend only on the last
/// row of R (the direction of G's z axis seen in O), so a rotation of G about
/// its z axis (a yaw or pos-yaw alignment) leaves them unchanged.
struct RollPitch {
  double roll_rad = 0.0;   ///< about O's x axis, in (-pi, pi]
  double pitch_rad = 0.0;  ///< about O's y axis, in [-pi/2, pi/2]
};
RollPitch rollPitch(const Mat3& R_G_O);

struct RollPitchError {
  ErrorStatistics roll_deg;   ///< |roll_est - roll_gt| (wrapped to [0, 180])
  ErrorStatistics pitch_deg;  ///< |pitch_est - pitch_gt|
  ErrorStatistics tilt_deg;   ///< angle between G's z axis seen in the estimated and in the true O
};

/// Per associated pair: the roll, pitch and tilt errors. No alignment is
/// needed (nor used): they are invariant to yaw and translation of G.
RollPitchError rollPitchError(const AssociatedPoses& poses);

}  // namespace skidvio
