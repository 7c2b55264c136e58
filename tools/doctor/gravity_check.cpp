#include "tools/doctor/gravity_check.h"

#include <algorithm>
#include <cmath>

#include "core/so3.h"

namespace skidvio {

GravityCheck checkGravity(const Vec3& mean_specific_force_I, bool at_rest, const Mat3& R_O_I,
                          double gravity_magnitude) {
  GravityCheck check;
  check.at_rest = at_rest;
  check.mean_specific_force_I = mean_specific_force_I;
  check.magnitude = mean_specific_force_I.norm();
  check.magnitude_error = check.magnitude - gravity_magnitude;
  if (check.magnitude > 0.0) check.up_I = mean_specific_force_I / check.magnitude;
  check.up_O = R_O_I * check.up_I;
  check.tilt_deg = std::acos(std::clamp(check.up_O.z(), -1.0, 1.0)) * 180.0 / M_PI;
  return check;
}

const std::array<Mat3, 24>& axisAlignedRotations() {
  static const std::array<Mat3, 24> rotations = [] {
    std::array<Mat3, 24> out;
    std::size_t count = 0;
    const int permutations[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    for (const auto& p : permutations) {
      for (int signs = 0; signs < 8; ++signs) {
        Mat3 R = Mat3::Zero();
        for (int row = 0; row < 3; ++row) R(row, p[row]) = ((signs >> row) & 1) ? -1.0 : 1.0;
        if (R.determinant() > 0.0) out[count++] = R;
      }
    }
    return out;
  }();
  return rotations;
}

Mat3 bestAxisAlignedRotation(const Vec3& up_I, const std::optional<Vec3>& forward_I, const Mat3& R_O_I_current) {
  double best_up = -2.0;
  for (const Mat3& R : axisAlignedRotations()) best_up = std::max(best_up, R.row(2).dot(up_I));
  Mat3 best = R_O_I_current;
  double best_score = -1e9;
  for (const Mat3& R : axisAlignedRotations()) {
    if (R.row(2).dot(up_I) < best_up - 1e-9) continue;
    const double score =
        forward_I ? R.row(0).dot(*forward_I) : -rotationAngleDeg(R_O_I_current.transpose() * R);
    if (score > best_score) best_score = score, best = R;
  }
  return best;
}

double rotationAngleDeg(const Mat3& R) { return Log(R).norm() * 180.0 / M_PI; }

}  // namespace skidvio
