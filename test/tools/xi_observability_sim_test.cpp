#include <catch2/catch.hpp>

#include <algorithm>
#include <deque>

#include "core/config_file.h"
#include "filter/xi_observability.h"
#include "tools/sim/simulator.h"

using namespace skidvio;

namespace {

struct FlagFractions {
  int steady = 0, steady_flagged = 0;    ///< windows whose true yaw rate is constant: straight, arc, stop-and-go
  int varying = 0, varying_flagged = 0;  ///< windows in which the true yaw rate changes
  double steady_fraction() const { return steady ? static_cast<double>(steady_flagged) / steady : 0.0; }
  double varying_fraction() const { return varying ? static_cast<double>(varying_flagged) / varying : 0.0; }
};

// 1 s evaluations (10 s window, after the first window) on noisy simulated
// wheels and gyro with the true xi, the gyro bias taken as the mean of the
// first 4 s at rest (as the static initialization does). Each window is
// classed by the range of the true yaw rate of O in it.
FlagFractions flagFractions(const std::string& scenario) {
  const RobotConfig robot = loadConfigFile(std::string(SKIDVIO_SOURCE_DIR) + "/config/sim_robot.yaml").robot;
  const sim::SimulatedData data = sim::simulate(robot, sim::builtinScenario(scenario), 1);
  XiObservabilityWindow window(10.0, 10.0,
                               XiObservabilityNoise{robot.wheels.speed_noise_density, robot.imu.gyroscope_noise_density});
  const Mat3 R_O_I = robot.T_I_O.R.transpose();
  Vec3 b_g = Vec3::Zero();
  int n_still = 0;
  for (const ImuSample& s : data.imu) {
    if (s.t_ns > fromSeconds(4.0)) break;
    b_g += s.w_m;
    ++n_still;
  }
  REQUIRE(n_still > 0);
  b_g /= n_still;
  std::size_t imu_i = 0, xi_i = 0;
  std::deque<std::pair<TimeNs, double>> true_w;  // true yaw rate of O over the window
  FlagFractions out;
  TimeNs next_eval = fromSeconds(10.0);
  for (const WheelSample& w : data.wheels) {
    while (imu_i + 1 < data.imu.size() && data.imu[imu_i + 1].t_ns <= w.t_ns) ++imu_i;
    while (xi_i + 1 < data.xi_truth.size() && data.xi_truth[xi_i + 1].t_ns <= w.t_ns) ++xi_i;
    window.add(w.t_ns, data.xi_truth[xi_i].xi, w.v_left, w.v_right, (R_O_I * (data.imu[imu_i].w_m - b_g)).z());
    true_w.emplace_back(w.t_ns, (R_O_I * data.imu_truth[imu_i].w_I).z());
    while (true_w.front().first < w.t_ns - fromSeconds(10.0)) true_w.pop_front();
    if (w.t_ns >= next_eval) {
      double lo = true_w.front().second, hi = lo;
      for (const auto& e : true_w) lo = std::min(lo, e.second), hi = std::max(hi, e.second);
      const bool flagged = window.evaluate().degenerate;
      if (hi - lo < 0.005) {
        ++out.steady;
        out.steady_flagged += flagged ? 1 : 0;
      } else {
        ++out.varying;
        out.varying_flagged += flagged ? 1 : 0;
      }
      next_eval += fromSeconds(1.0);
    }
  }
  return out;
}

}  // namespace

TEST_CASE("degeneracy flag on simulated straights and arcs, not in general motion", "[observability][sim]") {
  // `degenerate` is made of long straights and constant-radius arcs with its
  // true xi constant (the windows that span a change from one to the other are
  // general motion); `short` is general motion with one stop.
  const FlagFractions degenerate = flagFractions("degenerate");
  const FlagFractions general = flagFractions("short");
  INFO("degenerate: steady " << degenerate.steady << " windows, flagged " << degenerate.steady_fraction()
                             << "; varying " << degenerate.varying << ", flagged " << degenerate.varying_fraction()
                             << ". short: varying " << general.varying << ", flagged " << general.varying_fraction());
  REQUIRE(degenerate.steady > 60);
  REQUIRE(degenerate.varying > 20);
  REQUIRE(general.varying > 30);
  CHECK(degenerate.steady_fraction() >= 0.9);
  CHECK(degenerate.varying_fraction() <= 0.2);
  CHECK(general.varying_fraction() <= 0.1);
}
