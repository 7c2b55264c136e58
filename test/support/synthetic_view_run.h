#pragma once
/// The first seconds of the simulated `short` run through a SensorPipeline
/// with images, the camera frames being synthetic textured views (shifting
/// 4 px per frame) instead of rendered images: the frontend runs on every
/// frame the estimator wants, and no image is written to disk.
#include <functional>
#include <vector>

#include "core/error.h"
#include "support/synthetic_image.h"
#include "support/time_ordered_feed.h"
#include "tools/run/sensor_pipeline.h"
#include "tools/sim/simulator.h"

namespace skidvio::test {

struct SyntheticViewRun {
  std::vector<FeatureFrame> tracked;  ///< every frame the frontend tracked
  long keyframes = 0;
  long unreadable_images = 0;
  std::string first_unreadable_image;
};

/// `unreadable(k)` true: frame k's image fails to load (InputError naming it).
inline SyntheticViewRun runSyntheticViews(const RunConfig& config, double duration_s,
                                          const std::function<bool(std::size_t)>& unreadable = {}) {
  sim::SimulatorOptions scenario = sim::builtinScenario("short");
  scenario.max_duration_s = duration_s;
  const sim::SimulatedData data = sim::simulate(config.base.robot, scenario, 1);
  static const AnalyticTexture texture(1400.0, 900.0, 7u, 1400);
  SyntheticViewRun run;
  PipelineSinks sinks;
  sinks.on_tracked_frame = [&](const FeatureFrame& f) { run.tracked.push_back(f); };
  sinks.on_keyframe = [&](const KeyframeEstimate&) { ++run.keyframes; };
  SensorPipeline pipeline(config, CameraFeed::kImages, sinks);
  feedInTimeOrder(
      data, [&](const ImuSample& s, std::size_t) { pipeline.process(s); },
      [&](const WheelSample& s, std::size_t) { pipeline.process(s); },
      [&](const FeatureFrame& frame, std::size_t f) {
        CameraSample c;
        c.t_ns = frame.t_ns;
        c.source = "synthetic view " + std::to_string(f);
        const bool bad = unreadable && unreadable(f);
        const double shift = 4.0 * static_cast<double>(f);
        c.load_grey = [shift, bad, source = c.source]() -> cv::Mat {
          if (bad) throw InputError(source, "cannot decode the image");
          return texture.render(viewMap(0.0, cv::Point2d(200.0 + shift, 250.0), syntheticPrincipalPoint()),
                                syntheticViewSize());
        };
        pipeline.process(c);
      });
  pipeline.finish();
  run.unreadable_images = pipeline.unreadableImages();
  run.first_unreadable_image = pipeline.firstUnreadableImage();
  return run;
}

}  // namespace skidvio::test
