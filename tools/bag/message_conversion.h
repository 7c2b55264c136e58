#pragma once
/// ROS1 sensor messages to skidvio samples, by the rules of
/// docs/bag_import.md "Conversions and frames": the one conversion that
/// `skidvio import-bag` (reading a bag) and the `skidvio_ros` node
/// (subscribed to the topics) share, so the node on a played bag sees the
/// samples `run` sees on the imported folder.
#include <nav_msgs/Odometry.h>
#include <ros/time.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/JointState.h>

#include <opencv2/core.hpp>

#include <cstddef>
#include <optional>
#include <set>
#include <string>

#include "core/sensor_data.h"
#include "tools/bag/bag_import_options.h"
#include "tools/bag/wheel_speeds.h"

namespace skidvio::bag {

/// A sample's time: header.stamp in ns, or `fallback_ns` (the bag's record
/// time; the arrival time in the node) when the stamp is zero or the source
/// is StampSource::kBag. *zero_stamp (optional) says whether a zero stamp was replaced.
TimeNs messageStamp(const ros::Time& header_stamp, TimeNs fallback_ns, StampSource source, bool* zero_stamp);

/// What the chosen wheel message type needs of the options and lacks: the
/// wheel radius for JointState, b_eff for Odometry, joints of both sides or
/// neither. "" when complete; otherwise a message naming the keys to set.
std::string missingWheelOptions(const std::string& wheels_type, const std::string& topic,
                                const BagImportOptions& options);

/// sensor_msgs/Imu into frame I (BagImportOptions: imu_frame_id, R_I_M).
class ImuConverter {
 public:
  explicit ImuConverter(const BagImportOptions& options) : options_(options) {}
  /// The sample at t_ns; nullopt for a message whose covariance marks a
  /// field as absent (covariance[0] == -1) or with non-finite values.
  /// std::invalid_argument for a frame that is not I when no R_I_M is given.
  std::optional<ImuSample> convert(const sensor_msgs::Imu& msg, TimeNs t_ns);

  const std::set<std::string>& framesSeen() const { return frames_; }  ///< without leading '/'
  std::size_t rotated() const { return rotated_; }    ///< messages rotated by R_I_M
  std::size_t withoutData() const { return no_data_; }  ///< covariance[0] == -1
  std::size_t nonFinite() const { return non_finite_; }

 private:
  BagImportOptions options_;
  std::set<std::string> frames_;
  std::size_t rotated_ = 0, no_data_ = 0, non_finite_ = 0;
};

/// sensor_msgs/JointState (mean joint rate x wheel radius per side) or
/// nav_msgs/Odometry (l, r = v -/+ w b_eff / 2) into track speeds.
class WheelConverter {
 public:
  explicit WheelConverter(const BagImportOptions& options) : options_(options) {}
  /// nullopt for a message without usable velocities (or, before the joints
  /// are known, without names). std::invalid_argument when the joints of a
  /// side cannot be detected from the first named message.
  std::optional<WheelSample> convert(const sensor_msgs::JointState& msg, TimeNs t_ns);
  /// nullopt for non-finite twist values.
  std::optional<WheelSample> convert(const nav_msgs::Odometry& msg, TimeNs t_ns);

  /// The joints in use (given, or detected from the first named message).
  const std::optional<WheelJoints>& joints() const { return joints_; }
  std::size_t unusable() const { return unusable_; }

 private:
  BagImportOptions options_;
  std::optional<WheelJoints> joints_;
  std::size_t unusable_ = 0;
};

/// The image of a message as imageFromRaw / imageFromCompressed convert it
/// (std::invalid_argument for an encoding they do not support).
cv::Mat imageFromMessage(const sensor_msgs::Image& msg);
cv::Mat imageFromMessage(const sensor_msgs::CompressedImage& msg);

/// "imu_link" for "/imu_link": frames are compared without a leading '/'.
std::string withoutLeadingSlash(const std::string& frame);

}  // namespace skidvio::bag
