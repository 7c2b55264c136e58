/// Cost of the visual frontend on one core (issue 7): detection plus tracking
/// per keyframe on a 640x400 image with 150 features, and image decoding
/// separately. Run with --benchmark_repetitions=10 for medians.
#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <vector>

#include "core/dataset.h"
#include "core/so3.h"
#include "filter/estimator_config.h"
#include "frontend/feature_tracker.h"
#include "frontend/grid_detector.h"
#include "frontend/image_loader.h"
#include "support/synthetic_image.h"
#include "support/temp_dir.h"
#include "tools/run/run_config.h"

using namespace skidvio;
using namespace skidvio::test;

namespace {

constexpr double kDeg = M_PI / 180.0;

const AnalyticTexture& texture() {
  static const AnalyticTexture t(1400.0, 1000.0, 7u, 1700);
  return t;
}

/// A keyframe-like image sequence: each frame moves ~10 px and rolls 0.3 deg
/// from the previous one; the sequence goes out and back (ping-pong), so
/// consecutive frames are always one step apart and features keep leaving
/// and entering the view.
/// Roll (rad) of each frame of keyframes(), about the principal point.
const std::vector<double>& keyframeRolls() {
  static const std::vector<double> rolls = [] {
    std::vector<double> out;
    const int n = 24;
    for (int k = 0; k < n; ++k) out.push_back(0.3 * kDeg * std::sin(0.4 * k));
    for (int k = n - 2; k > 0; --k) out.push_back(out[static_cast<std::size_t>(k)]);
    return out;
  }();
  return rolls;
}

const std::vector<cv::Mat>& keyframes() {
  static const std::vector<cv::Mat> frames = [] {
    std::vector<cv::Mat> out;
    const int n = 24;
    for (int k = 0; k < n; ++k) {
      const double a = keyframeRolls()[static_cast<std::size_t>(k)];
      const cv::Point2d shift(380.0 + 9.0 * k, 300.0 + 4.0 * std::sin(0.3 * k) * k);
      out.push_back(texture().render(viewMap(a, shift, syntheticPrincipalPoint()), syntheticViewSize()));
    }
    for (int k = n - 2; k > 0; --k) out.push_back(out[static_cast<std::size_t>(k)]);
    return out;
  }();
  return frames;
}

/// Tracking one keyframe to the next. With rotation_aided, the camera rotation
/// between the frames is given (as the runner does from the gyro) and KLT
/// starts at the rotated positions.
void trackKeyframes(benchmark::State& state, bool rotation_aided) {
  const std::vector<cv::Mat>& frames = keyframes();
  const std::vector<double>& rolls = keyframeRolls();
  FeatureTracker tracker(FrontendOptions{}, syntheticCamera());
  TimeNs t = 0;
  std::size_t i = 0;
  tracker.track(t, frames[i]);
  double tracked = 0.0, fresh = 0.0, frames_done = 0.0;
  for (auto _ : state) {
    const std::size_t previous = i;
    i = (i + 1) % frames.size();
    t += 100'000'000;
    TrackingStats s;
    if (rotation_aided) {
      // A roll by a turns the camera frame by -a about its z axis (rotation_prediction_test.cpp).
      const Mat3 R_Ccur_Cprev = Exp(Vec3(0.0, 0.0, -(rolls[i] - rolls[previous])));
      benchmark::DoNotOptimize(tracker.track(t, frames[i], &s, R_Ccur_Cprev));
    } else {
      benchmark::DoNotOptimize(tracker.track(t, frames[i], &s));
    }
    tracked += s.tracked;
    fresh += s.new_features;
    frames_done += 1.0;
  }
  state.counters["tracked"] = tracked / frames_done;
  state.counters["new"] = fresh / frames_done;
}

void BM_TrackKeyframe(benchmark::State& state) { trackKeyframes(state, false); }
BENCHMARK(BM_TrackKeyframe)->Unit(benchmark::kMillisecond);

void BM_TrackKeyframeRotationAided(benchmark::State& state) { trackKeyframes(state, true); }
BENCHMARK(BM_TrackKeyframeRotationAided)->Unit(benchmark::kMillisecond);

void BM_DetectOnly(benchmark::State& state) {
  const cv::Mat& frame = keyframes().front();
  GridDetector detector(FrontendOptions{}, frame.cols, frame.rows);
  for (auto _ : state) benchmark::DoNotOptimize(detector.detect(frame, {}));
}
BENCHMARK(BM_DetectOnly)->Unit(benchmark::kMillisecond);

void BM_KltOnly(benchmark::State& state) {
  const std::vector<cv::Mat>& frames = keyframes();
  const FrontendOptions options;
  GridDetector detector(options, frames[0].cols, frames[0].rows);
  const std::vector<cv::Point2f> points = detector.detect(frames[0], {});
  KltTracker klt(options);
  ImagePyramid a, b;
  klt.buildPyramid(frames[0], a);
  std::vector<cv::Point2f> next;
  std::vector<KltStatus> status;
  for (auto _ : state) {
    klt.buildPyramid(frames[1], b);  // one new pyramid per keyframe
    klt.track(a, b, points, next, status);
    benchmark::DoNotOptimize(next.data());
  }
}
BENCHMARK(BM_KltOnly)->Unit(benchmark::kMillisecond);

/// The images of a real or rendered dataset (SKIDVIO_BENCH_DATASET=<folder>),
/// decoded up front: every second camera frame (about the keyframe spacing
/// of the simulator's runs), at most 400. The synthetic sequence above has
/// gentle motion and few new corners; a real sequence also measures the
/// re-detection after turns and the RANSAC on real outliers.
struct DatasetImages {
  std::vector<cv::Mat> frames;
  std::vector<TimeNs> stamps;
  std::shared_ptr<const CameraModel> camera;
};

const DatasetImages* datasetImages() {
  static const std::unique_ptr<DatasetImages> images = []() -> std::unique_ptr<DatasetImages> {
    const char* dir = std::getenv("SKIDVIO_BENCH_DATASET");
    if (dir == nullptr) return nullptr;
    auto out = std::make_unique<DatasetImages>();
    const RunConfig config = loadRunConfig((std::filesystem::path(dir) / "config.yaml").string());
    out->camera = calibrationFromRobot(config.base.robot).camera;
    const Dataset dataset(dir, config.base.dataset.timestamp_policy);
    ImageListReader reader = dataset.openImages();
    ImageEntry entry;
    for (int k = 0; reader.next(entry) && out->frames.size() < 400; ++k) {
      if (k % 2 != 0) continue;
      out->frames.push_back(loadGreyImage(dataset.layout().imagePath(entry).string()));
      out->stamps.push_back(entry.t_ns);
    }
    return out;
  }();
  return images.get();
}

/// Tracking through a dataset's images in order (no gyro rotation given),
/// starting over at the end of the preloaded frames.
void BM_TrackDatasetImages(benchmark::State& state) {
  const DatasetImages* images = datasetImages();
  if (images == nullptr || images->frames.size() < 2) {
    state.SkipWithError("set SKIDVIO_BENCH_DATASET to a dataset folder with cam0 images");
    return;
  }
  const std::size_t n = images->frames.size();
  auto tracker = std::make_unique<FeatureTracker>(FrontendOptions{}, images->camera);
  std::size_t i = 0;
  double fresh = 0.0, frames_done = 0.0;
  for (auto _ : state) {
    if (i == n) {  // back to the start: a new tracker, as after a camera blackout
      state.PauseTiming();
      tracker = std::make_unique<FeatureTracker>(FrontendOptions{}, images->camera);
      i = 0;
      state.ResumeTiming();
    }
    TrackingStats s;
    benchmark::DoNotOptimize(tracker->track(images->stamps[i], images->frames[i], &s));
    fresh += s.new_features;
    frames_done += 1.0;
    ++i;
  }
  state.counters["new"] = fresh / frames_done;
  state.counters["frames"] = static_cast<double>(n);
}
BENCHMARK(BM_TrackDatasetImages)->Unit(benchmark::kMillisecond);

std::vector<unsigned char> encoded(const char* extension) {
  std::vector<unsigned char> bytes;
  cv::imencode(extension, keyframes().front(), bytes);
  return bytes;
}

void BM_DecodePng(benchmark::State& state) {
  const std::vector<unsigned char> bytes = encoded(".png");
  for (auto _ : state) benchmark::DoNotOptimize(decodeGreyImage(bytes));
  state.counters["kB"] = static_cast<double>(bytes.size()) / 1024.0;
}
BENCHMARK(BM_DecodePng)->Unit(benchmark::kMillisecond);

void BM_DecodeJpeg(benchmark::State& state) {
  const std::vector<unsigned char> bytes = encoded(".jpg");
  for (auto _ : state) benchmark::DoNotOptimize(decodeGreyImage(bytes));
  state.counters["kB"] = static_cast<double>(bytes.size()) / 1024.0;
}
BENCHMARK(BM_DecodeJpeg)->Unit(benchmark::kMillisecond);

/// Read from the (page-cached) file plus decode, as ImageLoader does.
void BM_LoadPngFile(benchmark::State& state) {
  TempDir dir;
  const std::vector<unsigned char> bytes = encoded(".png");
  const std::string path = dir.write("frame.png", std::string(bytes.begin(), bytes.end())).string();
  for (auto _ : state) benchmark::DoNotOptimize(loadGreyImage(path));
}
BENCHMARK(BM_LoadPngFile)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  cv::setNumThreads(1);  // the budget is for one core
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
