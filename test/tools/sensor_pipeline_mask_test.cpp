// frontend.mask_path reaches the tracker of every run (SensorPipeline): no
// feature of a tracked frame lies in the masked region or within border_px
// of it.
#include <catch2/catch.hpp>
#include <opencv2/imgcodecs.hpp>

#include <fstream>
#include <limits>

#include "support/synthetic_image.h"
#include "support/temp_dir.h"
#include "tools/run/sensor_pipeline.h"
#include "tools/sim/simulator.h"

using namespace skidvio;

namespace {

// The first seconds of the simulated `short` run with the camera frames as
// synthetic textured views (shifting a little per frame) instead of rendered
// images: the frontend runs, no image is written to disk.
std::vector<FeatureFrame> trackedFrames(const RunConfig& config) {
  sim::SimulatorOptions scenario = sim::builtinScenario("short");
  scenario.max_duration_s = 6.0;
  const sim::SimulatedData data = sim::simulate(config.base.robot, scenario, 1);
  static const test::AnalyticTexture texture(1400.0, 900.0, 7u, 1400);
  std::vector<FeatureFrame> tracked;
  PipelineSinks sinks;
  sinks.on_tracked_frame = [&](const FeatureFrame& f) { tracked.push_back(f); };
  SensorPipeline pipeline(config, CameraFeed::kImages, sinks);
  std::size_t i = 0, w = 0, f = 0;
  while (i < data.imu.size() || w < data.wheels.size() || f < data.frames.size()) {
    const TimeNs never = std::numeric_limits<TimeNs>::max();
    const TimeNs ti = i < data.imu.size() ? data.imu[i].t_ns : never;
    const TimeNs tw = w < data.wheels.size() ? data.wheels[w].t_ns : never;
    const TimeNs tf = f < data.frames.size() ? data.frames[f].t_ns : never;
    if (ti <= tw && ti <= tf) {
      pipeline.process(data.imu[i++]);
    } else if (tw <= tf) {
      pipeline.process(data.wheels[w++]);
    } else {
      CameraSample c;
      c.t_ns = tf;
      c.source = "synthetic view " + std::to_string(f);
      const double shift = 4.0 * static_cast<double>(f++);
      c.load_grey = [shift] {
        return texture.render(test::viewMap(0.0, cv::Point2d(200.0 + shift, 250.0), test::syntheticPrincipalPoint()),
                              test::syntheticViewSize());
      };
      pipeline.process(c);
    }
  }
  pipeline.finish();
  return tracked;
}

double lowestFeatureRow(const std::vector<FeatureFrame>& frames) {
  double v_max = 0.0;
  for (const FeatureFrame& frame : frames)
    for (const FeatureObservation& o : frame.features) v_max = std::max(v_max, o.uv.y());
  return v_max;
}

}  // namespace

TEST_CASE("frontend.mask_path: a run's tracker keeps out of the masked rows", "[tools][frontend]") {
  const test::TempDir dir;
  cv::Mat mask(400, 640, CV_8UC1, cv::Scalar(255));
  mask.rowRange(260, 400).setTo(0);  // the robot's body in the bottom rows
  REQUIRE(cv::imwrite((dir.path() / "mask.png").string(), mask));
  const std::string yaml = std::string(SKIDVIO_SOURCE_DIR) + "/config/sim_robot.yaml";

  const std::vector<FeatureFrame> unmasked = trackedFrames(loadRunConfig(yaml));
  REQUIRE(unmasked.size() >= 5);
  CHECK(lowestFeatureRow(unmasked) > 300.0);  // the texture has corners in the bottom rows

  RunConfig masked_config = loadRunConfig(yaml);
  masked_config.frontend.mask_path = (dir.path() / "mask.png").string();
  const std::vector<FeatureFrame> masked = trackedFrames(masked_config);
  REQUIRE(masked.size() >= 5);
  CHECK(lowestFeatureRow(masked) < 260.0 - masked_config.frontend.border_px);
}

TEST_CASE("frontend.mask_path: relative to the config file's folder", "[tools][config]") {
  const test::TempDir dir;
  const std::string text = "frontend:\n  mask_path: masks/body.png\n";
  const std::filesystem::path base = std::filesystem::path(SKIDVIO_SOURCE_DIR) / "config" / "sim_robot.yaml";
  std::filesystem::copy_file(base, dir.path() / "robot.yaml");
  {
    std::ofstream out(dir.path() / "robot.yaml", std::ios::app);
    out << text;
  }
  const RunConfig config = loadRunConfig((dir.path() / "robot.yaml").string());
  CHECK(config.frontend.mask_path == (dir.path() / "masks" / "body.png").lexically_normal().string());
}
