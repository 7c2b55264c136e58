#pragma once
/// A dataset folder (DESIGN.md section 10) written as a ROS1 bag, the
/// inverse of importBag (docs/bag_import.md "Writing a bag"): what a robot
/// would have recorded, so a simulated dataset can be played into the ROS
/// node (`skidvio export-bag`, test/ros/). Importing the bag back gives the
/// dataset again, up to one ulp in the wheel speeds (v / radius * radius).
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "core/types.h"

namespace skidvio::bag {

struct BagExportOptions {
  std::string imu_topic = "/imu/data";             ///< sensor_msgs/Imu in frame imu_frame
  std::string wheels_topic = "/joint_states";      ///< JointState, or Odometry with wheels_as_odometry
  std::string camera_topic = "/camera/image_raw";  ///< Image (or CompressedImage); "" = no camera
  std::string imu_frame = "imu_link";
  /// JointState: one joint per side, velocity v / wheel_radius (rad/s).
  std::vector<std::string> left_joints = {"left_wheel"}, right_joints = {"right_wheel"};
  double wheel_radius = 0.0;  ///< m (> 0 for JointState)
  /// Odometry: the twist v = (l + r)/2, w = (r - l)/b_eff of a diff-drive controller.
  bool wheels_as_odometry = false;
  double effective_track_width = 0.0;  ///< m (> 0 for Odometry)
  /// CompressedImage with the PNG file's bytes instead of a raw Image
  /// (mono8, mono16, bgr8 or bgra8 as the PNG stores it).
  bool compressed_images = false;
  /// Record time = stamp + delay per stream, as transport delays make it on
  /// a robot (rosbag play publishes in record-time order), ns >= 0.
  TimeNs imu_delay_ns = 0, wheel_delay_ns = 0, camera_delay_ns = 0;
  /// Added to every stamp (ns): ROS reads a zero header.stamp as "not set",
  /// and simulated data starts at 0 (the first stamp must become > 0).
  TimeNs time_shift_ns = 0;
};

struct BagExportReport {
  std::size_t imu = 0, wheels = 0, images = 0;
};

/// Writes bag_path from the dataset at `dataset` (imu0, wheel0, cam0 images
/// when present and a camera topic is given). Holds the IMU and wheel
/// streams in memory to write everything in record-time order. Throws
/// InputError for an unusable dataset or image, std::invalid_argument for
/// options that cannot work (no radius for JointState, no b_eff for
/// Odometry, a negative delay, a stamp that would be zero or negative).
BagExportReport exportBag(const std::filesystem::path& dataset, const BagExportOptions& options,
                          const std::string& bag_path);

}  // namespace skidvio::bag
