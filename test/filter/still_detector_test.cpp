// The still test scaled by the configured noise (issue 17): rest is found on
// IMUs from 1x to 30x the simulator's noise and with a vibration line, at
// 30 Hz as at 200 Hz; motion is not taken for rest.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "filter/still_detector.h"

using namespace skidvio;

namespace {

constexpr double kGyroDensity = 1.2217e-4;   // config/sim_robot.yaml (BMI160)
constexpr double kAccelDensity = 1.7652e-3;

struct ImuWindow {
  double rate_hz = 200.0;
  double noise_factor = 1.0;        ///< times the densities above
  double vibration_rad_s = 0.0;     ///< amplitude of a 6 Hz line on the gyro's x axis
  double yaw_rate_rad_s = 0.0;      ///< a steady turn about z
  double yaw_ramp_rad_s = 0.0;      ///< a turn starting: 0 -> this over the window
};

std::vector<ImuSample> imuWindow(const ImuWindow& w, std::mt19937_64& rng) {
  const double dt = 1.0 / w.rate_hz;
  std::normal_distribution<double> gyro(0.0, w.noise_factor * kGyroDensity / std::sqrt(dt));
  std::normal_distribution<double> accel(0.0, w.noise_factor * kAccelDensity / std::sqrt(dt));
  std::vector<ImuSample> out;
  const int n = static_cast<int>(std::lround(0.5 * w.rate_hz)) + 1;  // the default 0.5 s window
  for (int i = 0; i < n; ++i) {
    const double t = i * dt;
    ImuSample s;
    s.t_ns = fromSeconds(t);
    s.w_m = Vec3(0.003 + gyro(rng), -0.002 + gyro(rng), 0.001 + gyro(rng));  // a bias is not motion
    s.w_m.x() += w.vibration_rad_s * std::sin(2.0 * M_PI * 6.0 * t);
    s.w_m.z() += w.yaw_rate_rad_s + w.yaw_ramp_rad_s * t / 0.5;
    s.a_m = Vec3(accel(rng), accel(rng), 9.81 + accel(rng));
    out.push_back(s);
  }
  return out;
}

std::vector<WheelSample> parkedWheels(double rate_hz) {
  std::vector<WheelSample> out;
  for (int i = 0; i <= static_cast<int>(std::lround(0.5 * rate_hz)); ++i)
    out.push_back({fromSeconds(i / rate_hz), 0.0, 0.0});
  return out;
}

StillDetectorOptions configured(double noise_factor) {
  StillDetectorOptions o;
  o.gyro_noise_density = noise_factor * kGyroDensity;
  o.accel_noise_density = noise_factor * kAccelDensity;
  return o;
}

// Share of windows found still over many draws.
double stillShare(const ImuWindow& w, const StillDetectorOptions& options, std::mt19937_64& rng) {
  int still = 0;
  constexpr int kDraws = 200;
  for (int k = 0; k < kDraws; ++k) still += detectStill(imuWindow(w, rng), parkedWheels(10.0), options).still;
  return static_cast<double>(still) / kDraws;
}

}  // namespace

TEST_CASE("still test: rest is found on IMUs from 1x to 30x the default noise, at 200 and 30 Hz", "[still]") {
  std::mt19937_64 rng(7);
  for (double factor : {1.0, 3.0, 10.0, 30.0}) {
    for (double rate : {200.0, 30.0}) {
      ImuWindow w;
      w.rate_hz = rate;
      w.noise_factor = factor;
      INFO("noise " << factor << "x at " << rate << " Hz");
      CHECK(stillShare(w, configured(factor), rng) > 0.98);
    }
  }
  // What the old fixed thresholds did with a 3x IMU at 200 Hz: rest missed
  // often (the robot started "in motion").
  StillDetectorOptions fixed;
  fixed.max_gyro_norm = 0.02;
  fixed.spike_factor = 0.0;
  ImuWindow noisy;
  noisy.noise_factor = 3.0;
  CHECK(stillShare(noisy, fixed, rng) < 0.9);
}

TEST_CASE("still test: a 6 Hz vibration line of 0.03 rad/s does not veto rest", "[still]") {
  std::mt19937_64 rng(8);
  ImuWindow w;
  w.vibration_rad_s = 0.03;
  CHECK(stillShare(w, configured(1.0), rng) > 0.98);
}

TEST_CASE("still test: a turn, a turn starting and rolling wheels are not rest", "[still]") {
  std::mt19937_64 rng(9);
  ImuWindow turning;
  turning.yaw_ramp_rad_s = 0.3;  // from rest to 0.3 rad/s in 0.5 s: a per-axis std of 0.09
  CHECK(stillShare(turning, configured(1.0), rng) == 0.0);
  // With 30x noise the IMU cannot tell a slow turn starting; the wheels can.
  ImuWindow spin;
  spin.noise_factor = 30.0;
  std::vector<WheelSample> spinning = parkedWheels(10.0);
  for (WheelSample& s : spinning) {
    s.v_left = -0.1;
    s.v_right = 0.1;
  }
  CHECK_FALSE(detectStill(imuWindow(spin, rng), spinning, configured(30.0)).still);
}
