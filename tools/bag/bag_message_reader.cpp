#include "tools/bag/bag_message_reader.h"

#include <cstring>

namespace skidvio::bag {

void SerializedLengthCheck::fixed(std::uint64_t bytes) {
  if (bytes > left_) throw std::invalid_argument("a message field of " + std::to_string(bytes) +
                                                 " bytes runs past the message's end (" + std::to_string(left_) +
                                                 " bytes left)");
  data_ += bytes;
  left_ -= bytes;
}

std::uint32_t SerializedLengthCheck::length() {
  const std::uint8_t* at = data_;
  fixed(4);
  std::uint32_t n = 0;
  std::memcpy(&n, at, sizeof n);
  return n;
}

void SerializedLengthCheck::stringArray() {
  const std::uint32_t n = length();
  for (std::uint32_t i = 0; i < n; ++i) string();  // each string needs its 4-byte length: n is bounded by the bytes
}

template <>
void checkArrayLengths<sensor_msgs::JointState>(SerializedLengthCheck& in) {
  in.header();
  in.stringArray();  // name
  for (int i = 0; i < 3; ++i) in.array(sizeof(double));  // position, velocity, effort
}

template <>
void checkArrayLengths<sensor_msgs::Image>(SerializedLengthCheck& in) {
  in.header();
  in.fixed(4 + 4);  // height, width
  in.string();      // encoding
  in.fixed(1 + 4);  // is_bigendian, step
  in.array(1);      // data
}

template <>
void checkArrayLengths<sensor_msgs::CompressedImage>(SerializedLengthCheck& in) {
  in.header();
  in.string();  // format
  in.array(1);  // data
}

}  // namespace skidvio::bag
