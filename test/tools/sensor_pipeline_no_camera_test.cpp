// A run without a camera stream (none in the dataset, `run --camera none`)
// is wheel-inertial for either estimator: the BA made no keyframe at all
// (it has no camera timeout), the filter's run is that of use_camera false.
// Also the `estimator` key: it picks the BA or the filter.
#include <catch2/catch.hpp>

#include <algorithm>
#include <fstream>

#include "support/key_effect_run.h"
#include "support/temp_dir.h"
#include "tools/run/dataset_runner.h"
#include "tools/run/variant_run.h"
#include "tools/sim/dataset_export.h"

using namespace skidvio;

namespace {

// 6 s of short (3 s at rest, the start of the straight) as a dataset folder.
void writeShortStart(const std::filesystem::path& dir) {
  sim::SimulatedData data = test::shortStart();
  auto cut = [](auto& samples) {
    samples.erase(std::remove_if(samples.begin(), samples.end(), [](const auto& s) { return s.t_ns > fromSeconds(6.0); }),
                  samples.end());
  };
  cut(data.imu);
  cut(data.wheels);
  cut(data.frames);
  cut(data.groundtruth);
  cut(data.gps);
  cut(data.xi_truth);
  sim::writeSimulatedDataset(data, dir);
  sim::writeSimulationConfig(test::simRobotConfig().base, sim::builtinScenario("short"), 1, dir);
}

std::vector<KeyframeEstimate> runWithout(const std::filesystem::path& dir, const std::vector<std::string>& overrides) {
  std::vector<KeyframeEstimate> estimates;
  RunCallbacks callbacks;
  callbacks.on_keyframe = [&](const KeyframeEstimate& e) { estimates.push_back(e); };
  runDataset(dir.string(), loadRunConfig((dir / "config.yaml").string(), overrides), CameraSource::kNone, callbacks);
  return estimates;
}

}  // namespace

TEST_CASE("without a camera stream both estimators run wheel-inertial, and `estimator` picks one", "[tools][config][keys]") {
  const test::TempDir dir;
  writeShortStart(dir.path());
  const std::vector<KeyframeEstimate> filter = runWithout(dir.path(), {});
  const std::vector<KeyframeEstimate> filter_off = runWithout(dir.path(), {"filter.use_camera=false"});
  REQUIRE(filter.size() > 5);
  REQUIRE(filter.size() == filter_off.size());
  for (std::size_t k = 0; k < filter.size(); ++k) CHECK(filter[k].T_G_O.p == filter_off[k].T_G_O.p);
  // The filter flags the start at rest as degenerate for xi; the BA has no such flag.
  auto flagged = [](const std::vector<KeyframeEstimate>& estimates) {
    return std::count_if(estimates.begin(), estimates.end(), [](const KeyframeEstimate& e) { return e.xi_degenerate; });
  };
  CHECK(flagged(filter) > 0);
#ifdef SKIDVIO_HAVE_CERES
  const std::vector<KeyframeEstimate> ba = runWithout(dir.path(), {"estimator=ba"});
  CHECK(ba.size() > 5);  // 0 before
  CHECK(flagged(ba) == 0);
#endif
}

TEST_CASE("config_used.yaml of a run without a camera feed says use_camera false", "[tools][config]") {
  const test::TempDir dir;
  writeShortStart(dir.path() / "data");
  const RunConfig config = loadRunConfig((dir.path() / "data" / "config.yaml").string());
  auto useCameraLine = [&](CameraSource source, const std::string& out) {
    runIntoFolder(dir.path() / "data", config, source, dir.path() / out, {}, 1.0, false, {});
    std::ifstream in(dir.path() / out / "config_used.yaml");
    for (std::string line; std::getline(in, line);)
      if (line.find("use_camera:") != std::string::npos) return line.substr(line.find_first_not_of(' '));
    return std::string();
  };
  CHECK(useCameraLine(CameraSource::kNone, "none").rfind("use_camera: false", 0) == 0);
  CHECK(useCameraLine(CameraSource::kAuto, "auto").rfind("use_camera: true", 0) == 0);
}
