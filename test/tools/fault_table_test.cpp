// The fault table (docs/health.md "Faults a robot meets"): each fault a robot
// meets, injected into the simulated `short` run (seeds 1-3), with its
// expected outcome: every run completes, the fault shows in the counters or
// events of every seed, and the final drift and ATE, averaged over the seeds,
// stay within a stated bound of the clean runs'. Over several seeds because
// one run's drift carries the chaos of its gate decisions: one release of xi
// earlier or later at a terrain step moves seed 2's drift by 0.1 m without
// any fault (docs/health.md). The WARN lines print the table's numbers.
#include <catch2/catch.hpp>

#include <array>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include "core/config_file.h"
#include "support/simulated_run.h"
#include "support/temp_dir.h"
#include "tools/sim/dataset_export.h"
#include "tools/sim/simulator.h"

using namespace skidvio;

namespace {

using Run = test::SimulatedRun;
using Runs = std::vector<Run>;  // one per seed of kSeeds

constexpr std::array<std::uint64_t, 3> kSeeds = {1, 2, 3};

const SkidvioConfig &robot() {
  static const SkidvioConfig r = loadConfigFile(std::string(SKIDVIO_SOURCE_DIR) + "/config/sim_robot.yaml");
  return r;
}

const sim::SimulatedData &cleanData(std::uint64_t seed) {
  static std::map<std::uint64_t, sim::SimulatedData> data;
  auto it = data.find(seed);
  if (it == data.end())
    it = data.emplace(seed, sim::simulate(robot().robot, sim::builtinScenario("short"), seed)).first;
  return it->second;
}

bool inside(TimeNs t, double begin_s, double end_s) { return t >= fromSeconds(begin_s) && t < fromSeconds(end_s); }

// The data of every seed with `fault` applied in memory, written, then
// `file_fault` applied to the written folder (for what only a file can hold:
// repeated or swapped rows), and run.
Runs runWithFault(const test::TempDir &dir, const std::string &name,
                  const std::function<void(sim::SimulatedData &)> &fault,
                  const std::function<void(const std::filesystem::path &)> &file_fault = {}) {
  Runs runs;
  for (const std::uint64_t seed : kSeeds) {
    sim::SimulatedData data = cleanData(seed);
    if (fault) fault(data);
    const std::filesystem::path dataset = dir.path() / (name + "_" + std::to_string(seed));
    sim::writeSimulatedDataset(data, dataset);
    sim::writeSimulationConfig(robot(), sim::builtinScenario("short"), seed, dataset);
    if (file_fault) file_fault(dataset);
    runs.push_back(test::runDatasetFolder(dataset));
  }
  return runs;
}

// The clean runs, once for every section.
const Runs &cleanRuns() {
  static const test::TempDir dir;
  static const Runs runs = runWithFault(dir, "clean", {});
  return runs;
}

std::vector<std::string> readLines(const std::filesystem::path &path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

void writeLines(const std::filesystem::path &path, const std::vector<std::string> &lines) {
  std::ofstream out(path);
  for (const std::string &line : lines) out << line << "\n";
}

double driftOf(const Run &r) {
  REQUIRE(r.accuracy);
  return r.accuracy->final_drift.norm();
}

double ateOf(const Run &r) {
  REQUIRE(r.accuracy);
  return r.accuracy->ate_posyaw.translation_m.rmse;
}

double meanOf(const Runs &runs, double (*metric)(const Run &)) {
  double sum = 0.0;
  for (const Run &r : runs) sum += metric(r);
  return sum / static_cast<double>(runs.size());
}

// Checks the runs against the clean ones (mean final drift and mean ATE
// within ratio x clean + slack) and prints the table row, with each seed's
// drift.
void checkBound(const std::string &fault, const Runs &runs, double ratio, double slack_m) {
  const Runs &clean = cleanRuns();
  const double d = meanOf(runs, driftOf), d0 = meanOf(clean, driftOf), e = meanOf(runs, ateOf),
               e0 = meanOf(clean, ateOf);
  std::ostringstream seeds;
  for (std::size_t i = 0; i < runs.size(); ++i) seeds << " " << driftOf(runs[i]) << " (" << driftOf(clean[i]) << ")";
  WARN("| " << fault << " | " << d << " m | " << d / d0 << "x | " << e << " m | " << e / e0
            << "x | per seed:" << seeds.str() << " |");
  CHECK(d < ratio * d0 + slack_m);
  CHECK(e < ratio * e0 + slack_m);
}

}  // namespace

TEST_CASE(
    "fault table: each fault is survived, shows in the report, and costs "
    "bounded drift",
    "[faults]") {
  const test::TempDir dir;
  const Runs &clean = cleanRuns();
  WARN("| clean | " << meanOf(clean, driftOf) << " m | 1x | " << meanOf(clean, ateOf) << " m | 1x | |");

  SECTION("IMU silent for 1 s") {
    const Runs runs = runWithFault(dir, "imu_gap", [](sim::SimulatedData &d) {
      d.imu.erase(std::remove_if(d.imu.begin(), d.imu.end(), [](const ImuSample &s) { return inside(s.t_ns, 30, 31); }),
                  d.imu.end());
    });
    for (const Run &r : runs) CHECK(r.summary.counters.imu_gaps == 1);
    checkBound("IMU silent 1 s", runs, 2.0, 0.05);
  }
  SECTION("wheels silent for 5 s") {
    const Runs runs = runWithFault(dir, "wheel_gap", [](sim::SimulatedData &d) {
      d.wheels.erase(
          std::remove_if(d.wheels.begin(), d.wheels.end(), [](const WheelSample &s) { return inside(s.t_ns, 30, 35); }),
          d.wheels.end());
    });
    for (const Run &r : runs) CHECK(r.summary.counters.odometry_gaps > 0);
    checkBound("wheels silent 5 s", runs, 2.0, 0.05);
  }
  SECTION("camera silent for 10 s") {
    const Runs runs = runWithFault(dir, "blackout", [](sim::SimulatedData &d) {
      d.frames.erase(std::remove_if(d.frames.begin(), d.frames.end(),
                                    [](const FeatureFrame &f) { return inside(f.t_ns, 25, 35); }),
                     d.frames.end());
    });
    for (const Run &r : runs) CHECK(r.summary.counters.camera_blackouts == 1);
    checkBound("camera silent 10 s", runs, 3.0, 0.05);
  }
  SECTION("camera frozen on one frame for 5 s") {
    const Runs runs = runWithFault(dir, "frozen", [](sim::SimulatedData &d) {
      const FeatureFrame *held = nullptr;
      for (FeatureFrame &f : d.frames) {
        if (!inside(f.t_ns, 25, 30)) continue;
        if (!held) {
          held = &f;
          continue;
        }
        f.features = held->features;  // the driver repeats the last image with new stamps
      }
    });
    // Detected: keyframes repeating the last one's tracks while moving are
    // used without features.
    for (const Run &r : runs) CHECK(r.summary.counters.frozen_frames > 5);
    for (const Run &c : clean) CHECK(c.summary.counters.frozen_frames == 0);
    for (const Run &r : runs) CHECK(test::eventsContaining(r.summary, "camera frozen") == 1);
    for (const Run &r : runs) CHECK(test::eventsContaining(r.summary, "camera unfrozen") == 1);
    checkBound("camera frozen 5 s", runs, 2.0, 0.05);
  }
  SECTION("every 50th IMU row repeated in the file") {
    const Runs runs = runWithFault(dir, "imu_repeated", {}, [](const std::filesystem::path &dataset) {
      const std::vector<std::string> in = readLines(dataset / "imu0" / "data.csv");
      std::vector<std::string> out;
      for (std::size_t i = 0; i < in.size(); ++i) {
        out.push_back(in[i]);
        if (i > 0 && i % 50 == 0) out.push_back(in[i]);
      }
      writeLines(dataset / "imu0" / "data.csv", out);
    });
    for (const Run &r : runs) CHECK(r.summary.imu_stats.duplicated > 100);
    checkBound("every 50th IMU row repeated", runs, 1.1, 0.01);
  }
  SECTION("IMU rows swapped in pairs every 100 rows") {
    const Runs runs = runWithFault(dir, "imu_swapped", {}, [](const std::filesystem::path &dataset) {
      std::vector<std::string> lines = readLines(dataset / "imu0" / "data.csv");
      for (std::size_t i = 100; i + 1 < lines.size(); i += 100) std::swap(lines[i], lines[i + 1]);
      writeLines(dataset / "imu0" / "data.csv", lines);
    });
    for (const Run &r : runs) CHECK(r.summary.imu_stats.out_of_order > 50);
    checkBound("IMU rows swapped every 100", runs, 1.2, 0.02);
  }
  SECTION("gyro spikes within the physical range, 1 sample in 1000") {
    const Runs runs = runWithFault(dir, "gyro_spikes", [](sim::SimulatedData &d) {
      for (std::size_t i = 500; i < d.imu.size(); i += 1000) d.imu[i].w_m.z() += 5.0;
    });
    for (const Run &r : runs) CHECK(r.summary.counters.gyro_spikes >= 10);
    checkBound("gyro +5 rad/s, 1 in 1000", runs, 1.2, 0.02);
  }
  SECTION("the left track slips: its encoder reads 3x for 2 s") {
    const Runs runs = runWithFault(dir, "slip", [](sim::SimulatedData &d) {
      for (WheelSample &w : d.wheels)
        if (inside(w.t_ns, 30, 32)) w.v_left *= 3.0;
    });
    for (std::size_t i = 0; i < runs.size(); ++i)
      CHECK(runs[i].summary.counters.odometry_gated_out > clean[i].summary.counters.odometry_gated_out);
    checkBound("left encoder 3x for 2 s", runs, 2.0, 0.05);
  }
  SECTION("the wheel clock jumps 0.3 s ahead at 30 s") {
    const Runs runs = runWithFault(dir, "wheel_clock", [](sim::SimulatedData &d) {
      for (WheelSample &w : d.wheels)
        if (w.t_ns >= fromSeconds(30)) w.t_ns += fromSeconds(0.3);
    });
    checkBound("wheel clock +0.3 s at 30 s", runs, 3.0, 0.1);
  }
}
