// frontend.mask_path reaches the tracker of every run (SensorPipeline): no
// feature of a tracked frame lies in the masked region or within border_px
// of it.
#include <catch2/catch.hpp>
#include <opencv2/imgcodecs.hpp>

#include <fstream>

#include "support/synthetic_view_run.h"
#include "support/temp_dir.h"

using namespace skidvio;

namespace {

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

  const std::vector<FeatureFrame> unmasked = test::runSyntheticViews(loadRunConfig(yaml), 6.0).tracked;
  REQUIRE(unmasked.size() >= 5);
  CHECK(lowestFeatureRow(unmasked) > 300.0);  // the texture has corners in the bottom rows

  RunConfig masked_config = loadRunConfig(yaml);
  masked_config.frontend.mask_path = (dir.path() / "mask.png").string();
  const std::vector<FeatureFrame> masked = test::runSyntheticViews(masked_config, 6.0).tracked;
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
