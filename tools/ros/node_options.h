#pragma once
/// Everything the `skidvio_ros` node is told (docs/ros.md "Parameters"):
/// the run config and the bag-import YAML that `run` and `import-bag` take,
/// and the node's own private parameters. Read from the parameter server
/// (`_config:=robot.yaml` on the command line sets ~config).
#include <string>
#include <vector>

#include "tools/bag/bag_import_options.h"
#include "tools/run/live_runner.h"
#include "tools/run/run_config.h"

namespace ros {
class NodeHandle;
}

namespace skidvio::ros_node {

/// When the IMU-rate odometry is published (~odometry).
enum class OdometrySource {
  kAhead,    ///< "ahead": as each IMU message arrives, predicted through the samples still in the window
  kInOrder,  ///< "in_order": once the window releases the sample: exactly `run --imu-rate`, window_s later
};

struct NodeOptions {
  std::string config_path;         ///< ~config: robot + filter + frontend YAML (as `run --config`)
  std::string import_config_path;  ///< ~import_config: bag-import YAML (topics, joints, IMU frame, b_eff)
  std::vector<std::string> overrides;  ///< ~set: "key=value" config overrides (as `run --set`)
  std::string profile = "default";     ///< ~profile: config profile under ~set (as `run --profile`)

  RunConfig run;                   ///< loaded from config_path with the overrides
  bag::BagImportOptions import;    ///< loaded from import_config_path, completed by the robot config

  /// Topics: the bag-import YAML's, or these relative names (remappable) when
  /// it leaves one empty. camera "none" (or no camera in the config, or
  /// filter.use_camera false): wheel-inertial, no camera subscription.
  std::string imu_topic = "imu", wheels_topic = "wheels", camera_topic = "camera";

  LiveOptions live;                ///< ~window_s, ~max_queued_samples, ~max_queued_frames
  double idle_flush_s = 0.5;       ///< ~idle_flush_s: wall s without any message before the queue is processed
  int imu_queue_size = 2000;       ///< ~imu_queue_size: subscriber queue of the IMU and wheel topics (messages)
  int camera_queue_size = 30;      ///< ~camera_queue_size: subscriber queue of the camera topic (messages)

  OdometrySource odometry = OdometrySource::kAhead;  ///< ~odometry: ahead or in_order
  std::string odom_frame = "odom";      ///< ~odom_frame: the frame G of the published poses
  std::string base_frame = "base_link"; ///< ~base_frame: the frame O (the robot base)
  bool publish_tf = true;               ///< ~publish_tf: odom_frame -> base_frame at IMU rate
  int path_max_poses = 5000;            ///< ~path_max_poses: keyframes kept in the published path
  double status_rate_hz = 1.0;          ///< ~status_rate_hz: the status topic's rate

  std::string output_dir;  ///< ~output_dir: also write run's per-keyframe files and a node report there
};

/// Reads and checks the private parameters of `private_nh` and loads both
/// YAML files. Throws InputError naming the parameter (or the file and
/// line) for a missing ~config, a wrong type or value, or a bad file.
NodeOptions readNodeOptions(const ros::NodeHandle& private_nh);

/// The range checks of readNodeOptions on options already filled: InputError
/// naming "~<parameter>".
void checkNodeOptions(const NodeOptions& options);

}  // namespace skidvio::ros_node
