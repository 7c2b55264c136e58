#pragma once
/// What `skidvio import-bag` takes from a ROS1 bag and how it converts it
/// (docs/bag_import.md). The options come from a small bag-import YAML
/// (config/bag_import/*.yaml), command-line flags over it, and the robot
/// config (wheel radius and geometric track width). Nothing here uses ROS.
#include <string>
#include <vector>

#include "core/config_reader.h"
#include "core/robot_config.h"
#include "core/types.h"

namespace skidvio::bag {

/// A topic name; "" = choose it by message type (auto-detection),
/// kNoTopic = do not import this stream.
constexpr const char* kNoTopic = "none";

struct BagTopicChoice {
  std::string imu;     ///< sensor_msgs/Imu -> imu0
  std::string wheels;  ///< sensor_msgs/JointState or nav_msgs/Odometry -> wheel0
  std::string camera;  ///< sensor_msgs/Image or sensor_msgs/CompressedImage -> cam0
  std::string gps;     ///< sensor_msgs/NavSatFix -> gps0
};

/// Which time a sample gets: the message's header.stamp (falling back to the
/// bag's record time when the stamp is zero), or always the record time.
enum class StampSource { kHeader, kBag };

struct BagImportOptions {
  BagTopicChoice topics;

  /// IMU: the message frame M is rotated into the config's IMU frame I,
  /// w_I = R_I_M w_M, a_I = R_I_M a_M (no lever arm: relabelling the axes of
  /// one sensor does not move it). A message whose header.frame_id equals
  /// imu_frame_id is already in I and is not rotated; every other one is
  /// rotated by R_I_M, which must then be given (has_R_I_M) unless
  /// imu_frame_id is empty (then R_I_M, identity by default, applies to all).
  std::string imu_frame_id;
  Mat3 R_I_M = Mat3::Identity();
  bool has_R_I_M = false;

  /// JointState wheels: joint names of each side (several are averaged);
  /// empty = the joints whose name contains "left" / "right".
  std::vector<std::string> left_joints;
  std::vector<std::string> right_joints;
  /// m; joint rad/s times this is the track speed. 0 = take
  /// kinematics.wheel_radius of the robot config.
  double wheel_radius = 0.0;

  /// Odometry wheels: the effective track width b_eff (m) the controller
  /// used, v = (l + r)/2, w = (r - l)/b_eff. 0 = track_width_multiplier times
  /// kinematics.track_width of the robot config (diff_drive_controller's
  /// wheel_separation_multiplier).
  double effective_track_width = 0.0;
  double track_width_multiplier = 0.0;  ///< 0 = not given

  StampSource stamp = StampSource::kHeader;
};

/// Reads a bag-import YAML section by section (topics, imu, wheels, time)
/// into `options`; absent keys keep their values. Joint lists may be YAML
/// lists or comma-separated strings. Throws InputError (file:line: key).
/// Call in.finish() afterwards for the unknown-key check.
void readBagImportOptions(ConfigReader& in, BagImportOptions& options);

/// Loads a bag-import YAML file (strict: unknown keys are errors).
BagImportOptions loadBagImportOptions(const std::string& path);

/// Fills what the options leave open from the robot config: wheel_radius
/// from kinematics.wheel_radius, effective_track_width from
/// track_width_multiplier * kinematics.track_width.
void applyRobotConfig(const RobotConfig& robot, BagImportOptions& options);

/// Splits "a, b,c" into {"a", "b", "c"} (spaces trimmed, empty parts dropped).
std::vector<std::string> splitNames(const std::string& text);

/// A rotation matrix, checked: orthonormal within kMaxRotationOrthonormalityError
/// and det +1, then re-orthonormalized. std::invalid_argument otherwise.
Mat3 checkedRotation(const Mat3& R);

}  // namespace skidvio::bag
