#pragma once
/// The topics of a ROS1 bag, and which of them feed each dataset stream
/// (docs/bag_import.md, "Topic detection").
#include <cstddef>
#include <string>
#include <vector>

#include "core/types.h"
#include "tools/bag/bag_import_options.h"

namespace skidvio::bag {

/// ROS message type names as the bag stores them.
namespace msg_type {
constexpr const char* kImu = "sensor_msgs/Imu";
constexpr const char* kJointState = "sensor_msgs/JointState";
constexpr const char* kOdometry = "nav_msgs/Odometry";
constexpr const char* kImage = "sensor_msgs/Image";
constexpr const char* kCompressedImage = "sensor_msgs/CompressedImage";
constexpr const char* kNavSatFix = "sensor_msgs/NavSatFix";
}  // namespace msg_type

struct TopicInfo {
  std::string topic;
  std::string type;            ///< e.g. "sensor_msgs/Imu"
  std::size_t messages = 0;
  TimeNs first_ns = 0;         ///< bag record time of the first message
  TimeNs last_ns = 0;          ///< ... and of the last
};

/// Throws InputError naming the file when it is not a readable ROS1 (v2.0)
/// bag, with a hint for ROS2 bags and for old v1.2 bags.
void checkIsRosBag(const std::string& bag_path);

/// Every topic of the bag, sorted by name. InputError for a file that is not a ROS1 bag.
std::vector<TopicInfo> listBagTopics(const std::string& bag_path);

/// The topic feeding each stream ("" = the stream is not imported) and its type.
struct TopicSelection {
  std::string imu;
  std::string wheels, wheels_type;  ///< JointState or Odometry
  std::string camera, camera_type;  ///< Image or CompressedImage
  std::string gps;
  std::vector<std::string> selected() const;
};

/// Resolves the choice against the bag's topics. A named topic must exist and
/// have a type the stream accepts (InputError otherwise, listing the bag's
/// topics). An empty choice auto-detects by type, in the stream's order of
/// preference (wheels: JointState, then Odometry; camera: Image, then
/// CompressedImage); several topics of one type are an error unless exactly
/// one contains the stream's hint (imu "data_raw", odometry "controller",
/// image "image_raw", gps "fix"). kNoTopic skips the stream. imu0 and
/// wheel0 are required.
TopicSelection selectTopics(const std::vector<TopicInfo>& topics, const BagTopicChoice& choice,
                            const std::string& bag_path);

}  // namespace skidvio::bag
