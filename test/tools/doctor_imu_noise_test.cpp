// IMU noise at rest, in motion and its Allan deviation
// (tools/doctor/imu_noise.h, allan_deviation.h) on white noise of known density.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "tools/doctor/imu_noise.h"

using namespace skidvio;

namespace {

constexpr double kRateHz = 200.0;
constexpr double kGyroDensity = 2e-3;   // rad/s/sqrt(Hz)
constexpr double kAccelDensity = 5e-3;  // m/s^2/sqrt(Hz)

/// seconds of white-noise IMU samples about a bias and gravity.
std::vector<ImuSample> whiteNoiseImu(double seconds, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> gyro(0.0, kGyroDensity * std::sqrt(kRateHz));
  std::normal_distribution<double> accel(0.0, kAccelDensity * std::sqrt(kRateHz));
  std::vector<ImuSample> imu;
  for (int k = 0; k < static_cast<int>(seconds * kRateHz); ++k) {
    ImuSample s;
    s.t_ns = 5'000'000LL * k;
    s.w_m = Vec3(0.01, -0.02, 0.005) + Vec3(gyro(rng), gyro(rng), gyro(rng));
    s.a_m = Vec3(0.0, 0.0, 9.81) + Vec3(accel(rng), accel(rng), accel(rng));
    imu.push_back(s);
  }
  return imu;
}

}  // namespace

TEST_CASE("doctor imu noise: white noise at rest is measured within 10 percent", "[doctor]") {
  const std::vector<ImuSample> imu = whiteNoiseImu(30.0, 7);
  const std::vector<StillPeriod> still = {{fromSeconds(2.0), fromSeconds(12.0)}, {fromSeconds(20.0), fromSeconds(28.0)}};
  const ImuRestNoise rest = measureRestNoise(imu, still, 1.0 / kRateHz);
  CHECK(rest.duration_s == Approx(18.0));
  for (int axis = 0; axis < 3; ++axis) {
    CHECK(rest.gyro_density[axis] == Approx(kGyroDensity).epsilon(0.1));
    CHECK(rest.accel_density[axis] == Approx(kAccelDensity).epsilon(0.1));
    CHECK(std::abs(rest.gyro_autocorrelation[axis]) < 0.1);  // white
  }
  CHECK((rest.gyro_bias - Vec3(0.01, -0.02, 0.005)).norm() < 1e-3);
  CHECK(rest.mean_accel.z() == Approx(9.81).margin(1e-3));
}

TEST_CASE("doctor imu noise: the in-motion residual reads white noise at its density", "[doctor]") {
  std::vector<ImuSample> imu = whiteNoiseImu(30.0, 8);
  // A smooth motion on top: the short moving average removes it.
  for (ImuSample& s : imu) s.w_m.z() += 0.5 * std::sin(0.5 * toSeconds(s.t_ns));
  const ImuMotionNoise motion = measureMotionNoise(imu, {}, 1.0 / kRateHz);
  CHECK(motion.window % 2 == 1);
  for (int axis = 0; axis < 3; ++axis) {
    CHECK(motion.gyro_density[axis] == Approx(kGyroDensity).epsilon(0.1));
    CHECK(motion.accel_density[axis] == Approx(kAccelDensity).epsilon(0.1));
  }
}

TEST_CASE("doctor imu noise: a vibration at rest shows as autocorrelation", "[doctor]") {
  std::vector<ImuSample> imu = whiteNoiseImu(20.0, 9);
  for (ImuSample& s : imu) s.w_m.x() += 0.05 * std::sin(2.0 * M_PI * 6.0 * toSeconds(s.t_ns));
  const ImuRestNoise rest = measureRestNoise(imu, {{0, fromSeconds(19.0)}}, 1.0 / kRateHz);
  CHECK(std::abs(rest.gyro_autocorrelation.x()) > 0.5);
  CHECK(std::abs(rest.gyro_autocorrelation.y()) < 0.1);
}

TEST_CASE("doctor allan deviation: white noise falls with slope -1/2 and reads its density at 1 s", "[doctor]") {
  // 300 s: at tau = 1 s the overlapping estimate then has ~450 degrees of
  // freedom (IEEE 952 C.1), a 1-sigma spread of ~3.3 %.
  const std::vector<ImuSample> imu = whiteNoiseImu(300.0, 10);
  const ImuAllanDeviation allan = measureAllanDeviation(imu, {0, fromSeconds(300.0)}, 1.0 / kRateHz);
  REQUIRE(allan.gyro.tau_s.size() > 20);
  CHECK(allan.gyro.tau_s.front() == Approx(1.0 / kRateHz));
  CHECK(allan.gyro.tau_s.back() <= 150.0);
  for (int axis = 0; axis < 3; ++axis) {
    CHECK(allanLogLogSlope(allan.gyro, axis, 0.005, 3.0) == Approx(-0.5).margin(0.05));
    CHECK(allanLogLogSlope(allan.accel, axis, 0.005, 3.0) == Approx(-0.5).margin(0.05));
    INFO("axis " << axis);
    CHECK(allan.gyro_density[axis] == Approx(kGyroDensity).epsilon(0.15));
    CHECK(allan.accel_density[axis] == Approx(kAccelDensity).epsilon(0.15));
  }
}
