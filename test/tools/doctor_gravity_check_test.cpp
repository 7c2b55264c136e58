// Gravity against T_I_O (tools/doctor/gravity_check.h): a right rotation
// passes, an IMU with swapped axes is flagged and the right one suggested.
#include <catch2/catch.hpp>

#include <set>

#include "tools/doctor/gravity_check.h"

using namespace skidvio;

namespace {

/// The Husky's imu_link in base_link (its README): x_O = -z_I, y_O = -x_I, z_O = y_I.
Mat3 huskyR_O_I() {
  Mat3 R;
  R << 0, 0, -1, -1, 0, 0, 0, 1, 0;
  return R;
}

}  // namespace

TEST_CASE("doctor gravity: the 24 axis-aligned rotations are distinct rotations", "[doctor]") {
  std::set<std::vector<double>> seen;
  for (const Mat3& R : axisAlignedRotations()) {
    CHECK(R.determinant() == Approx(1.0));
    CHECK((R * R.transpose()).isApprox(Mat3::Identity()));
    seen.insert(std::vector<double>(R.data(), R.data() + 9));
  }
  CHECK(seen.size() == 24);
}

TEST_CASE("doctor gravity: a right T_I_O passes", "[doctor]") {
  const Mat3 R_O_I = huskyR_O_I();
  const Vec3 f_I = R_O_I.transpose() * Vec3(0.0, 0.0, 9.80);  // at rest, up in I
  const GravityCheck check = checkGravity(f_I, true, R_O_I, 9.81);
  CHECK(check.tilt_deg < 0.1);
  CHECK(check.magnitude_error == Approx(-0.01));
}

TEST_CASE("doctor gravity: an IMU with swapped axes is flagged and its rotation suggested", "[doctor]") {
  const Mat3 R_O_I_true = huskyR_O_I();
  const Vec3 f_I = R_O_I_true.transpose() * Vec3(0.1, -0.2, 9.80);  // slightly tilted ground
  // The config claims the IMU's axes are the robot's.
  const GravityCheck check = checkGravity(f_I, true, Mat3::Identity(), 9.81);
  CHECK(check.tilt_deg > 80.0);
  // Gravity alone fixes O's z in I ...
  const Mat3 guess = bestAxisAlignedRotation(check.up_I, std::nullopt, Mat3::Identity());
  CHECK(guess.row(2).isApprox(R_O_I_true.row(2)));
  // ... and the forward axis from driving fixes the rest.
  const Vec3 forward_I = R_O_I_true.transpose() * Vec3(0.95, 0.2, 0.0).normalized();
  const Mat3 suggested = bestAxisAlignedRotation(check.up_I, forward_I, Mat3::Identity());
  CHECK(suggested.isApprox(R_O_I_true));
  CHECK(checkGravity(f_I, true, suggested, 9.81).tilt_deg < 2.0);
}
