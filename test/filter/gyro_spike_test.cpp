// Estimator::addImu interpolates away a one-sample gyro spike
// (SampleRangeOptions::max_gyro_spike_rad_s), and leaves real motion alone:
// a step that stays, a ramp, and spikes under the limit.
#include <catch2/catch.hpp>

#include "core/config_file.h"
#include "filter/estimator.h"
#include "filter/estimator_config.h"

using namespace skidvio;

namespace {

// Gyro z readings at 200 Hz, the accelerometer at rest; the spikes counted.
long spikesIn(const std::vector<double>& w_z, double limit = 3.0) {
  const SkidvioConfig robot = loadConfigFile(std::string(SKIDVIO_SOURCE_DIR) + "/config/sim_robot.yaml");
  EstimatorOptions options;
  applyRobotConfig(robot.robot, options);
  options.sample_range.max_gyro_spike_rad_s = limit;
  Estimator estimator(options, calibrationFromRobot(robot.robot));
  for (std::size_t i = 0; i < w_z.size(); ++i) {
    ImuSample s;
    s.t_ns = static_cast<TimeNs>(i) * 5'000'000;
    s.w_m = Vec3(0.0, 0.0, w_z[i]);
    s.a_m = Vec3(0.0, 0.0, 9.81);
    estimator.addImu(s);
  }
  return estimator.counters().gyro_spikes;
}

}  // namespace

TEST_CASE("gyro spikes: one sample far from both agreeing neighbours is repaired, motion is not", "[filter][faults]") {
  CHECK(spikesIn({0.0, 0.0, 5.0, 0.0, 0.0}) == 1);
  CHECK(spikesIn({1.0, 1.0, -3.5, 1.1, 1.0}) == 1);  // either sign, on a turn
  CHECK(spikesIn({0.0, 0.0, 5.0, 5.0, 5.0}) == 0);   // a step that stays
  CHECK(spikesIn({0.0, 2.0, 4.0, 6.0, 8.0}) == 0);   // a ramp (neighbours disagree)
  CHECK(spikesIn({0.0, 0.0, 2.9, 0.0, 0.0}) == 0);   // under the limit
  CHECK(spikesIn({0.0, 0.0, 5.0, 0.0, 0.0}, 0.0) == 0);  // 0: off
  CHECK(spikesIn({0.0, 0.0, 5.0, 0.0, 5.0, 0.0, 0.0}) == 2);  // alternating: each one between agreeing neighbours
}
