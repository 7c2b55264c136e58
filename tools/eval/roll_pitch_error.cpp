#include "tools/eval/roll_pitch_error.h"

#include <algorithm>
#include <cmath>

namespace skidvio {
namespace {

constexpr double kDegPerRad = 180.0 / M_PI;

/// |a - b| for angles, wrapped into [0, pi].
double angleDifference(double a, double b) {
  return std::abs(std::remainder(a - b, 2.0 * M_PI));
}

}  // namespace

RollPitch rollPitch(const Mat3& R_G_O) {
  // Last row of Rz(y) Ry(p) Rx(r): [-sin p, cos p sin r, cos p cos r].
  RollPitch rp;
  rp.roll_rad = std::atan2(R_G_O(2, 1), R_G_O(2, 2));
  rp.pitch_rad = std::atan2(-R_G_O(2, 0), std::hypot(R_G_O(2, 1), R_G_O(2, 2)));
  return rp;
}

RollPitchError rollPitchError(const AssociatedPoses& poses) {
  std::vector<double> roll, pitch, tilt;
  for (std::size_t i = 0; i < poses.est.size(); ++i) {
    const RollPitch est = rollPitch(poses.est[i].R), gt = rollPitch(poses.gt[i].R);
    roll.push_back(angleDifference(est.roll_rad, gt.roll_rad) * kDegPerRad);
    pitch.push_back(angleDifference(est.pitch_rad, gt.pitch_rad) * kDegPerRad);
    // G's z axis (up, against gravity) seen in O: the last row of R_G_O.
    const Vec3 z_est = poses.est[i].R.row(2).transpose(), z_gt = poses.gt[i].R.row(2).transpose();
    tilt.push_back(std::atan2(z_est.cross(z_gt).norm(), z_est.dot(z_gt)) * kDegPerRad);
  }
  RollPitchError e;
  e.roll_deg = errorStatistics(roll);
  e.pitch_deg = errorStatistics(pitch);
  e.tilt_deg = errorStatistics(tilt);
  return e;
}

}  // namespace skidvio
