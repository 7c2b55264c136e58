#include <catch2/catch.hpp>

#include "core/config_file.h"
#include "filter/xi_observability.h"
#include "tools/sim/simulator.h"

using namespace skidvio;

namespace {

// Fraction of 1 s evaluations (10 s window, after the first window) that flag
// xi as unidentifiable, on noisy simulated wheels and gyro with the true xi.
double degenerateFraction(const std::string& scenario) {
  const RobotConfig robot = loadConfigFile(std::string(SKIDVIO_SOURCE_DIR) + "/config/sim_robot.yaml").robot;
  const sim::SimulatedData data = sim::simulate(robot, sim::builtinScenario(scenario), 1);
  XiObservabilityWindow window(10.0, 0.02);
  const Mat3 R_O_I = robot.T_I_O.R.transpose();
  std::size_t imu_i = 0, xi_i = 0;
  int evaluations = 0, flagged = 0;
  TimeNs next_eval = fromSeconds(10.0);
  for (const WheelSample& w : data.wheels) {
    while (imu_i + 1 < data.imu.size() && data.imu[imu_i + 1].t_ns <= w.t_ns) ++imu_i;
    while (xi_i + 1 < data.xi_truth.size() && data.xi_truth[xi_i + 1].t_ns <= w.t_ns) ++xi_i;
    window.add(w.t_ns, data.xi_truth[xi_i].xi, w.v_left, w.v_right, (R_O_I * data.imu[imu_i].w_m).z());
    if (w.t_ns >= next_eval) {
      ++evaluations;
      flagged += window.evaluate().degenerate ? 1 : 0;
      next_eval += fromSeconds(1.0);
    }
  }
  REQUIRE(evaluations > 30);
  return static_cast<double>(flagged) / evaluations;
}

}  // namespace

TEST_CASE("degeneracy flag on simulated straights and arcs, not in general motion", "[observability][sim]") {
  // `degenerate` is made of long straights and constant-radius arcs (the
  // windows that span a change from one to the other are general motion);
  // `short` is general motion with one stop.
  const double on_degenerate = degenerateFraction("degenerate");
  const double on_general = degenerateFraction("short");
  INFO("flagged: degenerate " << on_degenerate << ", short " << on_general);
  CHECK(on_degenerate >= 0.7);
  CHECK(on_general <= 0.25);
}
