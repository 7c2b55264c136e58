// Gyro against wheel yaw rate (tools/doctor/yaw_rate_alignment.h) on
// synthetic streams whose offset, gain and smoothing are known.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>

#include "tools/doctor/yaw_rate_alignment.h"

using namespace skidvio;

namespace {

/// A yaw rate with slow turns and quick wiggles (rad/s), from incommensurate sines.
double yawRate(double t) {
  return 0.4 * std::sin(0.21 * t) + 0.25 * std::sin(0.73 * t + 1.0) + 0.12 * std::sin(2.3 * t + 0.5) +
         0.08 * std::sin(5.1 * t + 2.0) + 0.05 * std::sin(11.7 * t);
}

/// The mean of yawRate over [t - window/2, t + window/2] (numerically).
double movingAverage(double t, double window_s) {
  const int n = 200;
  double sum = 0.0;
  for (int k = 0; k < n; ++k) sum += yawRate(t - 0.5 * window_s + window_s * (k + 0.5) / n);
  return sum / n;
}

constexpr double kTrack = 0.5;  // m, b_eff

/// 200 Hz gyro (yaw about I's z) and 100 Hz wheels whose yaw rate is wheel_yaw(t), over 120 s.
void makeStreams(const std::function<double(double)>& wheel_yaw, std::vector<ImuSample>& imu,
                 std::vector<WheelSample>& wheels) {
  for (int k = 0; k < 120 * 200; ++k) {
    ImuSample s;
    s.t_ns = 5'000'000LL * k;
    s.w_m = Vec3(0.0, 0.0, yawRate(toSeconds(s.t_ns)));
    s.a_m = Vec3(0.0, 0.0, 9.81);
    imu.push_back(s);
  }
  for (int k = 0; k < 120 * 100; ++k) {
    WheelSample s;
    s.t_ns = 10'000'000LL * k;
    const double w = wheel_yaw(toSeconds(s.t_ns));
    s.v_left = 1.0 - 0.5 * kTrack * w;
    s.v_right = 1.0 + 0.5 * kTrack * w;
    wheels.push_back(s);
  }
}

}  // namespace

TEST_CASE("doctor yaw rate: a wheel stream delayed by 0.3 s and scaled by 0.9 is recovered", "[doctor]") {
  std::vector<ImuSample> imu;
  std::vector<WheelSample> wheels;
  makeStreams([](double t) { return 0.9 * yawRate(t - 0.3); }, imu, wheels);
  const YawRateAlignment a = alignYawRates(imu, wheels, Vec3::UnitZ(), Vec3::Zero(), kTrack);
  CHECK(a.raw.lag_s == Approx(0.3).margin(0.02));
  CHECK(a.suggestedTimeOffsetS() == Approx(-0.3).margin(0.02));
  CHECK(a.gain == Approx(0.9).margin(0.02));
  CHECK(a.raw.correlation > 0.99);
  CHECK_FALSE(a.raw.lag_at_limit);
  CHECK_FALSE(a.smoothing.has_value());
}

TEST_CASE("doctor yaw rate: a wheel leading the gyro gets a positive offset", "[doctor]") {
  std::vector<ImuSample> imu;
  std::vector<WheelSample> wheels;
  makeStreams([](double t) { return yawRate(t + 0.15); }, imu, wheels);
  const YawRateAlignment a = alignYawRates(imu, wheels, Vec3::UnitZ(), Vec3::Zero(), kTrack);
  CHECK(a.suggestedTimeOffsetS() == Approx(0.15).margin(0.02));
  CHECK(a.gain == Approx(1.0).margin(0.02));
}

TEST_CASE("doctor yaw rate: a 1 s moving average of the yaw rate is flagged as smoothed", "[doctor]") {
  std::vector<ImuSample> imu;
  std::vector<WheelSample> wheels;
  makeStreams([](double t) { return 1.1 * movingAverage(t - 0.4, 1.0); }, imu, wheels);
  const YawRateAlignment a = alignYawRates(imu, wheels, Vec3::UnitZ(), Vec3::Zero(), kTrack);
  REQUIRE(a.smoothing.has_value());
  CHECK(a.smoothing->smoothing_s == Approx(1.0));
  CHECK(a.smoothing->correlation > 0.99);
  CHECK(a.smoothing->lag_s == Approx(0.4).margin(0.02));
  // Against the matching average the gain is the true one.
  CHECK(a.gain == Approx(1.1).margin(0.02));
}
