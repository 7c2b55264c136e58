#pragma once
/// sensor_msgs/Image and sensor_msgs/CompressedImage payloads to OpenCV
/// images that PNG stores losslessly (8-bit grey, 8-bit BGR/BGRA, 16-bit
/// grey). Nothing here uses ROS: the message fields are passed in.
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace skidvio::bag {

/// The raw encodings imageFromRaw accepts (sensor_msgs/image_encodings names).
const std::vector<std::string>& supportedRawEncodings();

/// A raw image: `step` bytes per row (>= width * bytes per pixel), rows
/// top to bottom. mono8/8UC1 -> CV_8UC1; mono16/16UC1 -> CV_16UC1 (byte
/// order from is_bigendian); bgr8/8UC3 -> CV_8UC3; rgb8 -> CV_8UC3 in BGR;
/// bgra8/8UC4 -> CV_8UC4; rgba8 -> CV_8UC4 in BGRA; bayer_{rggb,bggr,gbrg,grbg}8
/// -> CV_8UC3 BGR (demosaiced). std::invalid_argument for another encoding,
/// a step too small or data shorter than height * step. The result owns its pixels.
cv::Mat imageFromRaw(const std::string& encoding, std::uint32_t width, std::uint32_t height, std::uint32_t step,
                     bool is_bigendian, const std::uint8_t* data, std::size_t size);

/// A compressed image (PNG, JPEG, ...: whatever OpenCV decodes), decoded
/// unchanged (no colour conversion, 16 bits kept). `format` is the message's
/// format field, used in errors only; "compressedDepth" images are
/// rejected. std::invalid_argument when it does not decode.
cv::Mat imageFromCompressed(const std::string& format, const std::vector<std::uint8_t>& data);

}  // namespace skidvio::bag
