// 2-D dead reckoning (tools/eval/dead_reckoning.h) on a circular arc whose
// end is known in closed form.
#include <catch2/catch.hpp>

#include <cmath>

#include "tools/eval/dead_reckoning.h"

using namespace skidvio;

namespace {

constexpr double kSpeed = 1.0;     // m/s
constexpr double kYawRate = 0.1;   // rad/s
constexpr double kTrack = 0.6;     // m
constexpr double kDuration = 10.0; // s

/// The end of the arc: (sin(w T), 1 - cos(w T)) v / w, heading w T.
Vec3 arcEnd() {
  const double a = kYawRate * kDuration;
  return Vec3(std::sin(a), 1.0 - std::cos(a), 0.0) * kSpeed / kYawRate;
}

std::vector<WheelSample> arcWheels(double v_scale = 1.0) {
  std::vector<WheelSample> wheels;
  for (int k = 0; k <= 1000; ++k) {
    WheelSample s;
    s.t_ns = 10'000'000LL * k;
    s.v_left = v_scale * (kSpeed - 0.5 * kTrack * kYawRate);
    s.v_right = v_scale * (kSpeed + 0.5 * kTrack * kYawRate);
    wheels.push_back(s);
  }
  return wheels;
}

}  // namespace

TEST_CASE("dead reckoning: wheels alone follow a circular arc", "[dead_reckoning]") {
  const std::vector<StampedPose> trajectory = deadReckonWheels(arcWheels(), kTrack);
  REQUIRE(trajectory.size() == 1001);
  CHECK(trajectory.front().T.p.norm() == 0.0);
  CHECK((trajectory.back().T.p - arcEnd()).norm() < 1e-6);
  CHECK(Log(trajectory.back().T.R).z() == Approx(kYawRate * kDuration));
  CHECK_THROWS_AS(deadReckonWheels(arcWheels(), 0.001), std::invalid_argument);
}

TEST_CASE("dead reckoning: wheel speed and gyro yaw rate, through R_O_I, minus the bias", "[dead_reckoning]") {
  // The IMU is mounted turned: O's z is I's y (R_O_I rows: x_O = -z_I, y_O = -x_I, z_O = y_I).
  Mat3 R_O_I;
  R_O_I << 0, 0, -1, -1, 0, 0, 0, 1, 0;
  const Vec3 bias_I(0.003, -0.002, 0.001);
  std::vector<ImuSample> imu;
  for (int k = 0; k <= 2000; ++k) {
    ImuSample s;
    s.t_ns = 5'000'000LL * k;
    s.w_m = R_O_I.transpose() * Vec3(0.0, 0.0, kYawRate) + bias_I;
    imu.push_back(s);
  }
  // The wheels disagree on the yaw rate (half the track): only their speed is used.
  const std::vector<StampedPose> trajectory = deadReckonWheelGyro(imu, arcWheels(), R_O_I, bias_I);
  REQUIRE(trajectory.size() == 2001);
  CHECK((trajectory.back().T.p - arcEnd()).norm() < 1e-6);

  // Wheel stamps 0.5 s late: the shifted stream covers the IMU from 0.5 s on.
  const std::vector<StampedPose> shifted = deadReckonWheelGyro(imu, arcWheels(), R_O_I, bias_I, 0.5);
  CHECK(shifted.front().t_ns == fromSeconds(0.5));
  CHECK(shifted.size() == 1901);
}
