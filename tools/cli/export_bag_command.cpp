// skidvio export-bag DATASET --out FILE.bag [--config robot.yaml]
// [--import-config bag_import.yaml] [--wheels-type joint_states|odometry]
// [--compressed] [--delays-ms imu,wheels,camera] [--time-shift-s S] [--force]: write a dataset
// folder as the ROS1 bag a robot would have recorded (docs/bag_import.md
// "Writing a bag"), e.g. to play a simulated dataset into skidvio_ros.
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "core/error.h"
#include "tools/cli/commands.h"
#include "tools/run/run_config.h"

#ifdef SKIDVIO_HAVE_ROSBAG
#include "tools/bag/bag_exporter.h"
#include "tools/bag/bag_import_options.h"
#endif

namespace skidvio::cli {
namespace {

struct ExportBagArgs {
  std::string dataset, out, config, import_config;
  std::string wheels_type = "joint_states";
  bool compressed = false;
  bool force = false;
  std::vector<double> delays_ms;
  double time_shift_s = 0.0;
};

#ifdef SKIDVIO_HAVE_ROSBAG

int runExportBag(const ExportBagArgs& a) {
  const std::filesystem::path out(a.out);
  if (std::filesystem::exists(out) && !a.force)
    throw InputError(a.out, "exists (use --force to overwrite)");
  const std::string config_path =
      a.config.empty() ? (std::filesystem::path(a.dataset) / "config.yaml").string() : a.config;
  const RunConfig config = loadRunConfig(config_path);
  // The topics, IMU frame, joints and b_eff an import of this bag would use.
  bag::BagImportOptions import;
  if (!a.import_config.empty()) import = bag::loadBagImportOptions(a.import_config);
  bag::applyRobotConfig(config.base.robot, import);

  bag::BagExportOptions o;
  if (!import.topics.imu.empty()) o.imu_topic = import.topics.imu;
  if (!import.topics.wheels.empty()) o.wheels_topic = import.topics.wheels;
  if (!import.topics.camera.empty()) o.camera_topic = import.topics.camera == bag::kNoTopic ? "" : import.topics.camera;
  if (!import.imu_frame_id.empty()) o.imu_frame = import.imu_frame_id;
  if (!import.left_joints.empty()) o.left_joints = import.left_joints;
  if (!import.right_joints.empty()) o.right_joints = import.right_joints;
  o.wheel_radius = import.wheel_radius;
  o.wheels_as_odometry = a.wheels_type == "odometry";
  o.effective_track_width = import.effective_track_width;
  if (o.wheels_as_odometry && import.topics.wheels.empty()) o.wheels_topic = "/wheel_odom";
  o.compressed_images = a.compressed;
  o.time_shift_ns = fromSeconds(a.time_shift_s);
  if (!a.delays_ms.empty()) {
    o.imu_delay_ns = fromSeconds(1e-3 * a.delays_ms[0]);
    o.wheel_delay_ns = fromSeconds(1e-3 * a.delays_ms[1]);
    o.camera_delay_ns = fromSeconds(1e-3 * a.delays_ms[2]);
  }
  bag::BagExportReport report;
  try {
    report = bag::exportBag(a.dataset, o, a.out);
  } catch (const std::invalid_argument& e) {
    throw InputError(config_path, e.what());
  }
  std::cout << "bag  " << a.out << "\n"
            << "  " << o.imu_topic << " (sensor_msgs/Imu, frame " << o.imu_frame << "): " << report.imu << "\n"
            << "  " << o.wheels_topic << (o.wheels_as_odometry ? " (nav_msgs/Odometry): " : " (sensor_msgs/JointState): ")
            << report.wheels << "\n";
  if (report.images > 0)
    std::cout << "  " << o.camera_topic << (o.compressed_images ? " (sensor_msgs/CompressedImage): " : " (sensor_msgs/Image): ")
              << report.images << "\n";
  return 0;
}

#endif

}  // namespace

void addExportBagCommand(CLI::App& app, Commands& commands) {
  CLI::App* sub = app.add_subcommand(
      "export-bag", "Write a dataset folder as a ROS1 bag, e.g. a simulated one for skidvio_ros (docs/bag_import.md)");
  auto a = std::make_shared<ExportBagArgs>();
  sub->add_option("DATASET", a->dataset, "dataset folder (DESIGN.md section 10)")->required();
  sub->add_option("--out", a->out, "the bag file to write")->required();
  sub->add_option("--config", a->config, "robot config: kinematics.wheel_radius, track_width (default: DATASET/config.yaml)");
  sub->add_option("--import-config", a->import_config,
                  "bag-import YAML whose topics, imu.frame_id, joints and b_eff the bag follows");
  sub->add_option("--wheels-type", a->wheels_type, "joint_states (default) or odometry (diff-drive twist)")
      ->check(CLI::IsMember({"joint_states", "odometry"}));
  sub->add_flag("--compressed", a->compressed, "images as sensor_msgs/CompressedImage (the PNG bytes)");
  sub->add_option("--delays-ms", a->delays_ms,
                  "record time = stamp + delay, per stream: imu,wheels,camera in ms (default 0,0,0)")
      ->expected(3)
      ->delimiter(',')
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--time-shift-s", a->time_shift_s,
                  "s added to every stamp (simulated data starts at 0, which ROS reads as an unset stamp)");
  sub->add_flag("--force", a->force, "overwrite an existing bag file");
  commands.push_back({sub, [a]() {
#ifdef SKIDVIO_HAVE_ROSBAG
                        return runExportBag(*a);
#else
                        return rosbagSupportMissing("export-bag");
#endif
                      }});
}

}  // namespace skidvio::cli
