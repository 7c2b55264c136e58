#pragma once
/// One message of a bag deserialized without trusting its bytes
/// (docs/bag_import.md "Damaged bags"). ROS's deserializer resizes a
/// variable-length array to the length it reads before it checks that the
/// bytes are there (ros/serialization.h, VectorSerializer::read), so one
/// damaged length in a JointState or an image costs gigabytes; a damaged
/// md5sum makes MessageInstance::instantiate return null. readBagMessage
/// checks every array length against the bytes left, then deserializes.
#include <rosbag/message_instance.h>
#include <ros/serialization.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace skidvio::bag {

/// Steps through serialized ROS1 message bytes as the deserializer reads
/// them, checking only that each field fits; std::invalid_argument when not.
class SerializedLengthCheck {
 public:
  SerializedLengthCheck(const std::uint8_t* data, std::size_t size) : data_(data), left_(size) {}

  void fixed(std::uint64_t bytes);
  void string() { fixed(length()); }
  /// std_msgs/Header: seq, stamp, frame_id.
  void header() {
    fixed(4 + 8);
    string();
  }
  void array(std::size_t element_bytes) { fixed(static_cast<std::uint64_t>(length()) * element_bytes); }
  void stringArray();

 private:
  std::uint32_t length();

  const std::uint8_t* data_;
  std::size_t left_;
};

/// The variable-length arrays of the message types that have them; the
/// others (Imu, Odometry, NavSatFix) hold only strings and fixed fields,
/// which the deserializer checks itself.
template <class Msg>
void checkArrayLengths(SerializedLengthCheck&) {}
template <>
void checkArrayLengths<sensor_msgs::JointState>(SerializedLengthCheck& in);
template <>
void checkArrayLengths<sensor_msgs::Image>(SerializedLengthCheck& in);
template <>
void checkArrayLengths<sensor_msgs::CompressedImage>(SerializedLengthCheck& in);

/// The message as Msg; std::invalid_argument naming the problem when its
/// connection is of another md5sum or its bytes do not hold a Msg.
template <class Msg>
Msg readBagMessage(const rosbag::MessageInstance& m) {
  if (!m.isType<Msg>())
    throw std::invalid_argument("a message whose connection has md5sum " + m.getMD5Sum() + ", not " +
                                ros::message_traits::md5sum<Msg>() + " of " + ros::message_traits::datatype<Msg>());
  std::vector<std::uint8_t> bytes(m.size());
  ros::serialization::OStream out(bytes.data(), static_cast<std::uint32_t>(bytes.size()));
  m.write(out);
  SerializedLengthCheck check(bytes.data(), bytes.size());
  checkArrayLengths<Msg>(check);
  Msg msg;
  try {
    ros::serialization::IStream in(bytes.data(), static_cast<std::uint32_t>(bytes.size()));
    ros::serialization::deserialize(in, msg);
  } catch (const ros::serialization::StreamOverrunException&) {
    throw std::invalid_argument("a message whose fields run past its " + std::to_string(bytes.size()) + " bytes");
  }
  return msg;
}

}  // namespace skidvio::bag
