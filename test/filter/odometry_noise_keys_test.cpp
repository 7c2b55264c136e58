// The keys of the wheel increment's covariance (wheels.speed_noise_density,
// filter.odometry.z_per_sqrt_m and roll_pitch_per_sqrt_m), from the YAML to
// the preintegrated increment (docs/config_audit.md).
#include <catch2/catch.hpp>

#include <vector>

#include "filter/odometry_preintegrator.h"
#include "support/filter_config.h"

using namespace skidvio;
using skidvio::test::filterConfigWith;

namespace {

// 1 s straight at 1 m/s on both tracks, 100 Hz, with the config's noise.
Mat6 straightCovariance(const std::vector<std::string>& overrides) {
  std::vector<WheelSample> straight;
  for (int i = 0; i <= 100; ++i) straight.push_back({i * 10'000'000LL, 1.0, 1.0});
  const test::FilterConfig c = filterConfigWith(overrides);
  return preintegrateWheels(straight, 0, fromSeconds(1.0), c.filter.kinematics.xi_prior, c.filter.odometry.noise).covariance;
}

}  // namespace

TEST_CASE("wheel increment noise keys: speed density for the planar rows, roughness for the others", "[config][keys][odometry]") {
  constexpr int x = kPosePosOffset, z = kPosePosOffset + 2, roll = kPoseRotOffset, pitch = kPoseRotOffset + 1,
                yaw = kPoseRotOffset + 2;
  const Mat6 base = straightCovariance({});
  auto planar = [&](const Mat6& P) { return P(yaw, yaw) + P.block<2, 2>(x, x).trace(); };
  // Twice the density: four times the variance of the planar rows, the others unchanged.
  const Mat6 speed = straightCovariance({"wheels.speed_noise_density=0.01"});
  CHECK(planar(speed) == Approx(4.0 * planar(base)).epsilon(1e-9));
  CHECK(speed(z, z) == base(z, z));
  // Roughness: variance (key)^2 per metre driven (1 m here), plus a fixed floor.
  const Mat6 rough_z = straightCovariance({"filter.odometry.z_per_sqrt_m=0.1"});
  CHECK(rough_z(z, z) - base(z, z) == Approx(0.01 - 0.0001).epsilon(1e-6));
  CHECK(rough_z(roll, roll) == base(roll, roll));
  const Mat6 rough_tilt = straightCovariance({"filter.odometry.roll_pitch_per_sqrt_m=0.05"});
  CHECK(rough_tilt(roll, roll) - base(roll, roll) == Approx(0.0025 - 0.000025).epsilon(1e-6));
  CHECK(rough_tilt(pitch, pitch) == rough_tilt(roll, roll));
  CHECK(rough_tilt(z, z) == base(z, z));
  CHECK(planar(rough_tilt) == planar(base));
}
