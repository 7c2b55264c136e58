// Each piece of the estimator shows in the end-to-end numbers: over five
// simulated `short` runs (seeds 11-15), switching the camera, the wheels,
// the ICR model (ordinary differential drive) or the estimation of xi off
// makes the run worse, and the full estimator is consistent (position NEES).
// Measured at this commit (means over the seeds): drift 0.11 % full, 1.27 %
// without the camera, 0.44 % without the wheels, 1.77 % ordinary, 0.44 %
// with xi frozen at its prior; alpha RMSE 0.015 against 0.032 frozen;
// position NEES 2.8 full, 58 frozen. Over seeds 1-10 the full drift is
// 0.25 +- 0.14 % and the NEES 4.2 +- 2.2. The bounds below are ratios with
// margin over those spreads. The ground manifold has no measurable effect on
// `short` with the camera on (0.2469 against 0.2472 % over seeds 1-10), so it
// is not among them.
#include <catch2/catch.hpp>

#include <map>

#include "core/config_file.h"
#include "support/simulated_run.h"
#include "support/temp_dir.h"
#include "tools/sim/dataset_export.h"
#include "tools/sim/simulator.h"

using namespace skidvio;

namespace {

struct Means {
  double drift_percent = 0.0;
  double nees_position = 0.0;
  double alpha_rmse = 0.0;  ///< mean of alpha_l and alpha_r
};

// Accumulates one run into the means over `n` runs.
void add(Means& m, const test::SimulatedRun& r, int n) {
  REQUIRE(r.accuracy);
  const RunAccuracy& a = *r.accuracy;
  m.drift_percent += 100.0 * a.final_drift.norm() / a.path_length_m / n;
  m.nees_position += a.nees_position / n;
  if (a.xi) m.alpha_rmse += 0.5 * (a.xi->rmse(XiIndex::alpha_l) + a.xi->rmse(XiIndex::alpha_r)) / n;
}

}  // namespace

TEST_CASE("end to end over seeds: the camera, the wheels, the ICR model and xi estimation each matter",
          "[estimator][ablation]") {
  const SkidvioConfig robot = loadConfigFile(std::string(SKIDVIO_SOURCE_DIR) + "/config/sim_robot.yaml");
  const sim::SimulatorOptions scenario = sim::builtinScenario("short");
  const std::vector<std::pair<std::string, std::vector<std::string>>> variants = {
      {"full", {}},
      {"no camera", {"filter.use_camera=false"}},
      {"no wheels", {"filter.use_wheels=false"}},
      {"ordinary", {"filter.mode=ordinary"}},
      {"xi frozen", {"kinematics.xi_prior_sigma=[1e-6,1e-6,1e-6,1e-6,1e-6]", "kinematics.xi_random_walk=[0,0,0,0,0]"}},
  };
  std::map<std::string, Means> means;
  constexpr int kSeeds = 5;
  for (std::uint64_t seed = 11; seed < 11 + kSeeds; ++seed) {
    const test::TempDir dir;
    const std::filesystem::path dataset = dir.path() / "data";
    sim::writeSimulatedDataset(sim::simulate(robot.robot, scenario, seed), dataset);
    sim::writeSimulationConfig(robot, scenario, seed, dataset);
    for (const auto& [name, overrides] : variants) add(means[name], test::runDatasetFolder(dataset, overrides), kSeeds);
  }
  for (const auto& [name, m] : means)
    WARN(name << ": drift " << m.drift_percent << " %, position NEES " << m.nees_position << ", alpha RMSE "
              << m.alpha_rmse);
  const Means& full = means["full"];
  CHECK(full.drift_percent < 0.5);
  CHECK(full.nees_position < 7.0);
  CHECK(full.drift_percent < 0.5 * means["no camera"].drift_percent);
  CHECK(full.drift_percent < 0.6 * means["no wheels"].drift_percent);
  CHECK(full.drift_percent < 0.3 * means["ordinary"].drift_percent);
  CHECK(full.drift_percent < 0.6 * means["xi frozen"].drift_percent);
  CHECK(full.alpha_rmse < 0.7 * means["xi frozen"].alpha_rmse);
  CHECK(means["xi frozen"].nees_position > 20.0);  // the NEES check sees a wrong model
}
