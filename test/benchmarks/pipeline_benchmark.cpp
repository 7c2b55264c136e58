// The whole pipeline as `skidvio run --camera images` runs it (issue 21):
// PNG read and decode, the frontend on the frames the estimator wants, and
// the estimator, over a rendered 20 s piece of the simulated `short` run,
// for the default config and each --profile. The counter that matters is
// cpu_ms_per_s: CPU of the run's thread per second of data. Run on one core:
//   taskset -c 0 build/bin/bench_pipeline --benchmark_repetitions=5
#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>

#include <filesystem>
#include <iostream>

#include "core/config_file.h"
#include "support/temp_dir.h"
#include "tools/run/dataset_runner.h"
#include "tools/run/run_profile.h"
#include "tools/sim/dataset_export.h"
#include "tools/sim/image_export.h"
#include "tools/sim/simulator.h"

using namespace skidvio;

namespace {

constexpr double kDataSeconds = 20.0;

// Rendered once per process (about 200 images, ~1 min on one core).
const std::filesystem::path& renderedDataset() {
  static const test::TempDir dir;
  static const std::filesystem::path dataset = [] {
    const std::string robot_path = std::string(SKIDVIO_SOURCE_DIR) + "/config/sim_robot.yaml";
    const SkidvioConfig robot = loadConfigFile(robot_path);
    sim::SimulatorOptions options = sim::builtinScenario("short");
    options.max_duration_s = kDataSeconds;
    const sim::SimulatedData data = sim::simulate(robot.robot, options, 5);
    const std::filesystem::path out = dir.path() / "short-20s";
    sim::writeSimulatedDataset(data, out);
    sim::writeSimulationConfig(robot, options, 5, out);
    std::cerr << "bench_pipeline: rendering " << data.frames.size() << " images into " << out << "\n";
    sim::ImageExportOptions render;
    render.threads = 1;
    sim::writeSimulationImages(data, robot.robot, out, render);
    return out;
  }();
  return dataset;
}

void BM_Pipeline(benchmark::State& st, const std::string& profile) {
  const std::filesystem::path& dataset = renderedDataset();
  const RunConfig config = loadRunConfig((dataset / "config.yaml").string(), withProfile(profile, {}));
  RunSummary summary;
  for (auto _ : st) summary = runDataset(dataset.string(), config, CameraSource::kImages, {});
  const double seconds = std::max(summary.data_duration_s, 1e-9);
  st.counters["cpu_ms_per_s"] = 1e3 * summary.cpu_s / seconds;
  st.counters["decode_ms_per_s"] = summary.decode_ms.totalMs() / seconds;
  st.counters["tracking_ms_per_s"] = summary.tracking_ms.totalMs() / seconds;
  st.counters["estimator_ms_per_s"] = 1e3 * summary.estimator_cpu_s / seconds;
  st.counters["keyframes"] = static_cast<double>(summary.counters.keyframes);
}
BENCHMARK_CAPTURE(BM_Pipeline, default, std::string("default"))->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_Pipeline, low_cpu, std::string("low-cpu"))->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

int main(int argc, char** argv) {
  cv::setNumThreads(1);  // the budget is for one core
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
