// The divergence monitor's signs (filter/divergence_monitor.h, docs/health.md):
// the filter's speed against the wheels', and without wheels its speed beyond
// the robot's top speed, each only after speed_keyframes in a row.
#include <catch2/catch.hpp>

#include "filter/divergence_monitor.h"

using namespace skidvio;

namespace {

DivergenceInput withoutWheels(double speed_m_s, double limit_m_s) {
  DivergenceInput in;
  in.v_filter_O = Vec3(speed_m_s, 0.0, 0.0);
  in.speed_limit_m_s = limit_m_s;
  return in;
}

}  // namespace

TEST_CASE("divergence: without wheels, a speed beyond the top speed fires after speed_keyframes in a row",
          "[divergence]") {
  DivergenceOptions options;
  options.speed_keyframes = 3;
  DivergenceMonitor monitor(options);
  CHECK(monitor.observe(withoutWheels(12.0, 10.0)).empty());
  CHECK(monitor.observe(withoutWheels(12.0, 10.0)).empty());
  const std::string why = monitor.observe(withoutWheels(12.0, 10.0));
  CHECK(why.find("beyond the robot's top speed") != std::string::npos);
  // The streaks restart after a detection.
  CHECK(monitor.observe(withoutWheels(12.0, 10.0)).empty());
}

TEST_CASE("divergence: a speed under the top speed, an interrupted streak or no limit never fire", "[divergence]") {
  DivergenceMonitor monitor{DivergenceOptions{}};
  for (int k = 0; k < 10; ++k) CHECK(monitor.observe(withoutWheels(9.0, 10.0)).empty());
  for (int k = 0; k < 10; ++k) CHECK(monitor.observe(withoutWheels(k % 3 == 2 ? 5.0 : 12.0, 10.0)).empty());
  for (int k = 0; k < 10; ++k) CHECK(monitor.observe(withoutWheels(1e6, 0.0)).empty());
}

TEST_CASE("divergence: with wheels, the filter's speed off the wheels' fires after speed_keyframes", "[divergence]") {
  DivergenceMonitor monitor{DivergenceOptions{}};
  DivergenceInput in;
  in.wheels_valid = true;
  in.v_wheels_O = Vec3(1.0, 0.0, 0.0);
  in.v_filter_O = Vec3(1.4, 0.0, 0.0);  // within max(0.5, 0.5 x 1) of the wheels
  for (int k = 0; k < 5; ++k) CHECK(monitor.observe(in).empty());
  in.v_filter_O = Vec3(2.0, 0.0, 0.0);
  CHECK(monitor.observe(in).empty());
  CHECK(monitor.observe(in).empty());
  CHECK(monitor.observe(in).find("against the wheels'") != std::string::npos);
}
