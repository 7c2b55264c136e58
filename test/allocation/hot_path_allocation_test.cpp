// Heap use of the per-keyframe hot paths, counted at malloc level
// (counting_allocator.h): the estimator over a whole simulated paper-loop
// (570 s) and the tracker over a long synthetic sequence. What they
// guarantee is bounded memory: the live heap and the allocations per
// keyframe do not grow with the length of the run. Issue 21 wants them
// allocation-free, and they are after the warm-up: the estimator (442 per
// keyframe before its storage was kept) and the tracker (294 per frame);
// docs/library.md "Memory".
#include <catch2/catch.hpp>

#include <opencv2/core/utility.hpp>

#include <algorithm>

#include "allocation/counting_allocator.h"
#include "filter/estimator.h"
#include "frontend/feature_tracker.h"
#include "support/synthetic_image.h"
#include "support/time_ordered_feed.h"
#include "tools/run/run_config.h"
#include "tools/sim/simulator.h"

using namespace skidvio;

namespace {

// Per third of the measured span: the largest live heap seen at a keyframe
// (frame) and the allocations per keyframe (frame).
struct Thirds {
  long long live_max[3] = {0, 0, 0};
  std::size_t allocations[3] = {0, 0, 0};
  long units[3] = {0, 0, 0};
  double perUnit(int k) const { return units[k] > 0 ? static_cast<double>(allocations[k]) / units[k] : 0.0; }
};

}  // namespace

TEST_CASE("heap: the estimator's live memory and allocations per keyframe stay flat over a 570 s run",
          "[allocation]") {
  const RunConfig config = loadRunConfig(std::string(SKIDVIO_SOURCE_DIR) + "/config/sim_robot.yaml");
  const sim::SimulatedData data = sim::simulate(config.base.robot, sim::builtinScenario("paper-loop"), 3);
  Estimator estimator(config.filter, calibrationFromRobot(config.base.robot));
  const TimeNs t0 = data.imu.front().t_ns, t1 = data.imu.back().t_ns;
  const TimeNs warm = t0 + fromSeconds(60.0);  // the window filled, xi settled
  Thirds thirds;
  std::vector<KeyframeEstimate> estimates;  // kept: takeEstimates swaps storage with it
  // One sample into the estimator at time t, counted once warm.
  const auto counted = [&](TimeNs t, const auto& add) {
    const test::AllocationCounter counter;
    add();
    estimator.takeEstimates(estimates);
    const long made = static_cast<long>(estimates.size());
    if (t < warm) return;
    const int k = std::min(2, static_cast<int>(3 * (t - warm) / (t1 - warm + 1)));
    thirds.allocations[k] += counter.count();
    thirds.units[k] += made;
    if (made > 0) thirds.live_max[k] = std::max(thirds.live_max[k], test::liveHeapBytes());
  };
  test::feedInTimeOrder(
      data, [&](const ImuSample& s, std::size_t) { counted(s.t_ns, [&] { estimator.addImu(s); }); },
      [&](const WheelSample& s, std::size_t) { counted(s.t_ns, [&] { estimator.addWheel(s); }); },
      [&](const FeatureFrame& s, std::size_t) { counted(s.t_ns, [&] { estimator.addFrame(s); }); });
  for (int k = 0; k < 3; ++k)
    WARN("third " << k << ": " << thirds.units[k] << " keyframes, " << thirds.perUnit(k)
                  << " allocations per keyframe, live heap max " << thirds.live_max[k] / 1024 << " kB");
  REQUIRE(thirds.units[0] > 100);
  REQUIRE(thirds.units[2] > 100);
  CHECK(thirds.live_max[2] < thirds.live_max[0] + 256 * 1024);
  CHECK(thirds.perUnit(2) <= 1.25 * thirds.perUnit(0));
  // Issue 21: none after the warm-up (442 per keyframe before the feature
  // database and the MSCKF reused their storage, 91 before the state's
  // covariance and the odometry and manifold updates did, 15.6 before the
  // feature Jacobian's rows had a fixed capacity, 2.2 before augmentClone's
  // t_d product, the ZUPT and the xi observability window went fixed-size,
  // 0.6-0.7 before Eigen's product blocks came from the stack
  // (EIGEN_STACK_ALLOCATION_LIMIT, core/CMakeLists.txt), the gate's retry
  // kept its storage, the events their text and the sample buffers and the
  // feature database's node lists were reserved). A single allocation fails this.
  for (int k = 0; k < 3; ++k) CHECK(thirds.allocations[k] == 0);
}

TEST_CASE("heap: the tracker's live memory and allocations per frame stay flat over 300 frames", "[allocation]") {
  // OpenCV sequential on this thread, as the skidvio executable runs it
  // (tools/cli/main.cpp). The tracker no longer runs OpenCV's parallel loops
  // (with them TBB's task split varied the count from run to run, ~1064 a
  // frame): with worker threads it is 0 as well.
  struct SequentialOpenCv {
    const int threads = cv::getNumThreads();
    SequentialOpenCv() { cv::setNumThreads(0); }
    ~SequentialOpenCv() { cv::setNumThreads(threads); }
  } sequential;
  const test::AnalyticTexture texture(3200.0, 900.0, 7u, 3000);
  FeatureTracker tracker(FrontendOptions{}, test::syntheticCamera());
  FeatureFrame frame;  // kept: track() reuses its storage
  Thirds thirds;
  const int warm = 10, frames = 300;
  for (int n = 0; n < frames; ++n) {
    // Back and forth along the texture, 8 px per frame, with a slow roll.
    const double along = 8.0 * (n % 200 < 100 ? n % 200 : 200 - n % 200);
    const cv::Mat grey = texture.render(
        test::viewMap(0.05 * std::sin(0.05 * n), cv::Point2d(300.0 + along, 250.0), test::syntheticPrincipalPoint()),
        test::syntheticViewSize());
    const test::AllocationCounter counter;
    tracker.track(fromSeconds(0.1 * (n + 1)), grey, frame);
    if (n < warm) continue;
    const int k = std::min(2, 3 * (n - warm) / (frames - warm));
    thirds.allocations[k] += counter.count();
    thirds.units[k] += 1;
    thirds.live_max[k] = std::max(thirds.live_max[k], test::liveHeapBytes());
  }
  for (int k = 0; k < 3; ++k)
    WARN("third " << k << ": " << thirds.units[k] << " frames, " << thirds.perUnit(k)
                  << " allocations per frame, live heap max " << thirds.live_max[k] / 1024 << " kB");
  CHECK(thirds.live_max[2] < thirds.live_max[0] + 256 * 1024);
  // Issue 21: measured 0 per frame in every third with Debian's OpenCV 4.6
  // (293.5 before the tracker kept its storage; 117-122 before our own FAST,
  // pyramid and Lucas-Kanade replaced cv::FAST's ~101 a frame,
  // buildOpticalFlowPyramid's 8 and calcOpticalFlowPyrLK's 11; ~146 more
  // before our own 5-point RANSAC replaced findEssentialMat). A single
  // allocation fails this.
  for (int k = 0; k < 3; ++k) CHECK(thirds.allocations[k] == 0);
}
