// An image that cannot be loaded costs its frame, not the run
// (SensorPipeline): the estimator goes on, the frames are counted and the
// first error is kept for the report.
#include <catch2/catch.hpp>

#include "support/synthetic_view_run.h"

using namespace skidvio;

TEST_CASE("sensor pipeline: unreadable images cost their frames, counted, and the run goes on", "[tools][faults]") {
  const RunConfig config = loadRunConfig(std::string(SKIDVIO_SOURCE_DIR) + "/config/sim_robot.yaml");
  const test::SyntheticViewRun clean = test::runSyntheticViews(config, 8.0);
  // Every third frame from frame 20 on is corrupt on disk.
  const test::SyntheticViewRun damaged =
      test::runSyntheticViews(config, 8.0, [](std::size_t k) { return k >= 20 && k % 3 == 0; });
  CHECK(clean.unreadable_images == 0);
  CHECK(clean.first_unreadable_image.empty());
  REQUIRE(clean.keyframes > 10);
  CHECK(damaged.unreadable_images > 0);
  CHECK_THAT(damaged.first_unreadable_image, Catch::Contains("synthetic view") && Catch::Contains("cannot decode"));
  // The keyframes keep coming: a bad frame is a frame without features.
  CHECK(damaged.keyframes >= clean.keyframes - 2);
  CHECK(damaged.tracked.size() + static_cast<std::size_t>(damaged.unreadable_images) >= clean.tracked.size() - 2);
}
