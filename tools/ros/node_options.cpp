#include "tools/ros/node_options.h"

#include <ros/node_handle.h>

#include "core/error.h"
#include "tools/run/run_profile.h"

namespace skidvio::ros_node {
namespace {

// A parameter of the given type, or the default; a parameter of another type
// is an error (NodeHandle::param would silently fall back to the default).
template <class T>
void readParam(const ros::NodeHandle& nh, const std::string& name, T& value) {
  if (!nh.hasParam(name)) return;
  if (!nh.getParam(name, value))
    throw InputError("~" + name, "has the wrong type (docs/ros.md lists every parameter and its type)");
}

void readSizeParam(const ros::NodeHandle& nh, const std::string& name, std::size_t& value) {
  int v = static_cast<int>(value);
  readParam(nh, name, v);
  if (v < 1) throw InputError("~" + name, "must be at least 1, got " + std::to_string(v));
  value = static_cast<std::size_t>(v);
}

// ~set: one "key=value" string or a list of them.
std::vector<std::string> readOverrides(const ros::NodeHandle& nh) {
  std::vector<std::string> list;
  if (!nh.hasParam("set")) return list;
  std::string one;
  if (nh.getParam("set", one)) return {one};
  if (nh.getParam("set", list)) return list;
  throw InputError("~set", "expected a string \"key=value\" or a list of them");
}

std::string topicOr(const std::string& configured, const std::string& fallback) {
  return configured.empty() ? fallback : configured;
}

}  // namespace

void checkNodeOptions(const NodeOptions& o) {
  auto fail = [](const std::string& name, const std::string& what) { throw InputError("~" + name, what); };
  if (!(o.live.window_s >= 0.0 && o.live.window_s <= 10.0)) fail("window_s", "must be in [0, 10] s");
  if (!(o.idle_flush_s > 0.0)) fail("idle_flush_s", "must be positive (s)");
  if (o.imu_queue_size < 1) fail("imu_queue_size", "must be at least 1");
  if (o.camera_queue_size < 1) fail("camera_queue_size", "must be at least 1");
  if (o.path_max_poses < 1) fail("path_max_poses", "must be at least 1");
  if (!(o.status_rate_hz > 0.0)) fail("status_rate_hz", "must be positive (Hz)");
  if (o.odom_frame.empty()) fail("odom_frame", "must not be empty");
  if (o.base_frame.empty()) fail("base_frame", "must not be empty");
  if (o.odom_frame == o.base_frame) fail("base_frame", "must differ from ~odom_frame");
}

NodeOptions readNodeOptions(const ros::NodeHandle& nh) {
  NodeOptions o;
  readParam(nh, "config", o.config_path);
  if (o.config_path.empty())
    throw InputError("~config", "give the robot config, e.g. _config:=config/husky_rl_test1.yaml (docs/ros.md)");
  readParam(nh, "import_config", o.import_config_path);
  o.overrides = readOverrides(nh);
  readParam(nh, "profile", o.profile);
  readParam(nh, "window_s", o.live.window_s);
  readSizeParam(nh, "max_queued_samples", o.live.max_queued_samples);
  readSizeParam(nh, "max_queued_frames", o.live.max_queued_frames);
  readParam(nh, "idle_flush_s", o.idle_flush_s);
  readParam(nh, "imu_queue_size", o.imu_queue_size);
  readParam(nh, "camera_queue_size", o.camera_queue_size);
  std::string odometry = "ahead";
  readParam(nh, "odometry", odometry);
  if (odometry != "ahead" && odometry != "in_order")
    throw InputError("~odometry", "expected ahead or in_order, got '" + odometry + "'");
  o.odometry = odometry == "ahead" ? OdometrySource::kAhead : OdometrySource::kInOrder;
  readParam(nh, "odom_frame", o.odom_frame);
  readParam(nh, "base_frame", o.base_frame);
  readParam(nh, "publish_tf", o.publish_tf);
  readParam(nh, "path_max_poses", o.path_max_poses);
  readParam(nh, "status_rate_hz", o.status_rate_hz);
  readParam(nh, "output_dir", o.output_dir);
  checkNodeOptions(o);

  o.run = loadRunConfig(o.config_path, withProfile(o.profile, o.overrides, "~profile"));
  // The node publishes the filter's IMU-rate prediction with its covariance
  // (Estimator::predictedAtLatestImu); the BA is for offline comparisons.
  if (o.run.estimator == EstimatorKind::kBa)
    throw InputError(o.config_path, "estimator: ba runs only offline (skidvio run); the node runs the filter");
  // wheels.time_offset_from_data measures over a whole recording, which a live
  // node does not have: wheels.time_offset_s it is (docs/config.md "wheels:").
  o.run.base.robot.wheels.time_offset_from_data = false;
  if (!o.import_config_path.empty()) o.import = bag::loadBagImportOptions(o.import_config_path);
  bag::applyRobotConfig(o.run.base.robot, o.import);
  o.imu_topic = topicOr(o.import.topics.imu, o.imu_topic);
  o.wheels_topic = topicOr(o.import.topics.wheels, o.wheels_topic);
  o.camera_topic = topicOr(o.import.topics.camera, o.camera_topic);
  if (o.imu_topic == bag::kNoTopic) throw InputError(o.import_config_path, "topics.imu: the node needs the IMU");
  if (o.wheels_topic == bag::kNoTopic) throw InputError(o.import_config_path, "topics.wheels: the node needs the wheels");
  return o;
}

}  // namespace skidvio::ros_node
