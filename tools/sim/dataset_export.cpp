#include "tools/sim/dataset_export.h"

#include <fstream>
#include <stdexcept>

#include "core/dataset.h"
#include "core/error.h"

namespace skidvio::sim {

void writeSimulatedDataset(const SimulatedData& data, const std::filesystem::path& dir) {
  DatasetWriter out(dir);
  for (const ImuSample& s : data.imu) out.imu().write(s);
  for (const WheelSample& s : data.wheels) out.wheels().write(s);
  for (const FeatureFrame& f : data.frames) out.tracks().write(f);
  for (const StampedPose& p : data.groundtruth) out.groundtruth().write(p);
  for (const GpsSample& g : data.gps) out.gps().write(g);
  for (const StampedXi& x : data.xi_truth) out.xiTruth().write(x);
  out.close();
}

std::string simulatorOptionsYaml(const SimulatorOptions& options, std::uint64_t seed) {
  ConfigWriter w;
  w.comment("skidvio simulate: the effective simulator options of this dataset (docs/simulator.md)");
  w.write("seed", std::to_string(seed), "--seed");
  writeSimulatorOptions(w, options);
  return w.str();
}

void writeSimulationConfig(const SkidvioConfig& config, const SimulatorOptions& options, std::uint64_t seed,
                           const std::filesystem::path& dir) {
  writeConfigFile(config, (dir / "config.yaml").string());
  const std::string path = (dir / "simulator.yaml").string();
  std::ofstream f(path);
  f << simulatorOptionsYaml(options, seed);
  f.close();
  if (!f) throw InputError(path, "cannot write the simulator options");
}

void writeDrawnRobot(const RobotConfig& base, const DrawnRobot& drawn, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir / "truth");
  const std::string path = (dir / "truth" / "robot.yaml").string();
  std::ofstream f(path);
  f << drawnRobotYaml(base, drawn);
  f.close();
  if (!f) throw InputError(path, "cannot write the drawn robot");
}

}  // namespace skidvio::sim
