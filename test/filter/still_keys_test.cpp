// The `filter.zupt:` keys from the YAML to the still test and the
// zero-velocity update (docs/config_audit.md): each limit of the still test
// decides a window built to sit on its edge, and the update's sigmas are its
// noise. still_window_s: test/tools/filter_keys_test.cpp.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "filter/still_detector.h"
#include "filter/zero_velocity_update.h"
#include "support/filter_config.h"

using namespace skidvio;
using skidvio::test::filterConfigWith;

namespace {

// 0.5 s of a parked robot: 200 Hz IMU reading gravity plus `gyro_of(i)` and an
// accelerometer norm wobble of `accel_wobble` (m/s^2 amplitude, 6 Hz),
// 100 Hz wheels at `wheel_of(t)`.
struct Window {
  std::vector<ImuSample> imu;
  std::vector<WheelSample> wheels;
};

template <class GyroOf, class WheelOf>
Window parked(GyroOf gyro_of, double accel_wobble, WheelOf wheel_of) {
  Window w;
  for (int i = 0; i <= 100; ++i) {
    const double t = 0.005 * i;
    w.imu.push_back({fromSeconds(t), gyro_of(i), Vec3(0.0, 0.0, 9.81 + accel_wobble * std::sin(2.0 * M_PI * 6.0 * t))});
  }
  for (int i = 0; i <= 50; ++i) {
    const double v = wheel_of(0.01 * i);
    w.wheels.push_back({fromSeconds(0.01 * i), v, v});
  }
  return w;
}

Vec3 quietGyro(int) { return Vec3::Zero(); }
double stopped(double) { return 0.0; }

bool still(const Window& w, const std::vector<std::string>& overrides = {}) {
  return detectStill(w.imu, w.wheels, filterConfigWith(overrides).filter.initialization.still).still;
}

}  // namespace

TEST_CASE("filter.zupt still keys: each limit decides a window on its edge", "[config][keys][still]") {
  // The wheels creeping at 0.015 m/s.
  const Window creeping = parked(quietGyro, 0.0, [](double) { return 0.015; });
  CHECK(still(creeping));
  CHECK_FALSE(still(creeping, {"filter.zupt.max_wheel_speed=0.01"}));

  // A 6 Hz vibration line of 0.03 rad/s on x: std 0.021, largest deviation 0.03.
  const Window vibrating = parked([](int i) { return Vec3(0.03 * std::sin(2.0 * M_PI * 6.0 * 0.005 * i), 0.0, 0.0); },
                                  0.0, stopped);
  CHECK(still(vibrating));
  CHECK_FALSE(still(vibrating, {"filter.zupt.max_gyro_std=0.015"}));
  CHECK_FALSE(still(vibrating, {"filter.zupt.max_gyro_deviation=0.02"}));
  // Without the floor, the white-noise limit (noise_factor sigmas of 1.7e-3 rad/s per sample) decides.
  CHECK_FALSE(still(vibrating, {"filter.zupt.max_gyro_std=0.001"}));
  CHECK(still(vibrating, {"filter.zupt.max_gyro_std=0.001", "filter.zupt.noise_factor=20"}));

  // One reading 0.05 rad/s off: under the 0.1 floor; without it, spike_factor sigmas decide.
  const Window jolted = parked([](int i) { return Vec3(i == 50 ? 0.05 : 0.0, 0.0, 0.0); }, 0.0, stopped);
  CHECK(still(jolted));
  CHECK_FALSE(still(jolted, {"filter.zupt.max_gyro_deviation=0.01"}));
  CHECK(still(jolted, {"filter.zupt.max_gyro_deviation=0.01", "filter.zupt.spike_factor=40"}));

  // An accelerometer norm wobbling by 0.12 m/s^2 (std 0.085): under the 0.1
  // floor, over noise_factor sigmas (0.075). The window's test alone (the
  // trailing part's mean, also held within max_accel_std, off).
  const Window shaking = parked(quietGyro, 0.12, stopped);
  CHECK(still(shaking, {"filter.zupt.recent_s=0"}));
  CHECK_FALSE(still(shaking, {"filter.zupt.recent_s=0", "filter.zupt.max_accel_std=0.02"}));

  // Rolling off at 0.08 m/s in the last 0.1 s: the window's mean (0.016 m/s) is
  // under max_wheel_speed, the trailing part is not.
  const Window starting = parked(quietGyro, 0.0, [](double t) { return t > 0.4 ? 0.08 : 0.0; });
  CHECK_FALSE(still(starting));
  CHECK(still(starting, {"filter.zupt.recent_s=0"}));
}

TEST_CASE("filter.zupt.sigma_velocity and sigma_gyro: the zero-velocity update's noise", "[config][keys][zupt]") {
  // After one update from a loose state, the velocity and gyro-bias variances
  // are about the update's own sigma^2 (the prior is far looser).
  auto updated = [](const std::vector<std::string>& overrides) -> VecX {  // a VecX: the diagonal of a temporary would dangle
    StateInit init;
    init.P_imu = Mat15::Identity();
    init.xi = (Vec5() << 0.0, 0.28, -0.28, 1.0, 1.0).finished();
    State state(init);
    REQUIRE(zeroVelocityUpdate(state, Vec3::Zero(), filterConfigWith(overrides).filter.zupt).ok());
    return state.covarianceOf({State::imuBlock()}).diagonal();
  };
  const VecX base = updated({});
  const VecX loose_v = updated({"filter.zupt.sigma_velocity=0.05"});
  const VecX loose_g = updated({"filter.zupt.sigma_gyro=0.05"});
  CHECK(base(ImuErr::kVel) == Approx(0.005 * 0.005).epsilon(1e-3));
  CHECK(loose_v(ImuErr::kVel) == Approx(0.05 * 0.05).epsilon(1e-2));
  CHECK(loose_v(ImuErr::kBg) == Approx(base(ImuErr::kBg)).epsilon(1e-9));
  CHECK(base(ImuErr::kBg) == Approx(0.005 * 0.005).epsilon(1e-3));
  CHECK(loose_g(ImuErr::kBg) == Approx(0.05 * 0.05).epsilon(1e-2));
  CHECK(loose_g(ImuErr::kVel) == Approx(base(ImuErr::kVel)).epsilon(1e-9));
}
