#include "tools/bag/image_conversion.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <stdexcept>

namespace skidvio::bag {

namespace {

struct RawLayout {
  const char* encoding;
  int cv_type;      ///< of the message's pixels
  int conversion;   ///< cv::cvtColor code to PNG's layout, -1 = none
};

// Bayer: ROS names the colours of the first 2x2 block; OpenCV names the
// pattern by the second row's second and third pixels, so ROS rggb is
// OpenCV's BG (as cv_bridge maps them).
const std::vector<RawLayout>& rawLayouts() {
  static const std::vector<RawLayout> layouts = {
      {"mono8", CV_8UC1, -1},         {"8UC1", CV_8UC1, -1},
      {"mono16", CV_16UC1, -1},       {"16UC1", CV_16UC1, -1},
      {"bgr8", CV_8UC3, -1},          {"8UC3", CV_8UC3, -1},
      {"rgb8", CV_8UC3, cv::COLOR_RGB2BGR},
      {"bgra8", CV_8UC4, -1},         {"8UC4", CV_8UC4, -1},
      {"rgba8", CV_8UC4, cv::COLOR_RGBA2BGRA},
      {"bayer_rggb8", CV_8UC1, cv::COLOR_BayerBG2BGR},
      {"bayer_bggr8", CV_8UC1, cv::COLOR_BayerRG2BGR},
      {"bayer_gbrg8", CV_8UC1, cv::COLOR_BayerGR2BGR},
      {"bayer_grbg8", CV_8UC1, cv::COLOR_BayerGB2BGR},
  };
  return layouts;
}

}  // namespace

const std::vector<std::string>& supportedRawEncodings() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const RawLayout& l : rawLayouts()) n.push_back(l.encoding);
    return n;
  }();
  return names;
}

cv::Mat imageFromRaw(const std::string& encoding, std::uint32_t width, std::uint32_t height, std::uint32_t step,
                     bool is_bigendian, const std::uint8_t* data, std::size_t size) {
  const RawLayout* layout = nullptr;
  for (const RawLayout& l : rawLayouts()) {
    if (encoding == l.encoding) layout = &l;
  }
  if (layout == nullptr) {
    std::string valid;
    for (const std::string& n : supportedRawEncodings()) valid += (valid.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unsupported image encoding '" + encoding + "' (supported: " + valid + ")");
  }
  if (width == 0 || height == 0) throw std::invalid_argument("empty image (" + std::to_string(width) + "x" +
                                                             std::to_string(height) + ")");
  const std::size_t row_bytes = static_cast<std::size_t>(width) * CV_ELEM_SIZE(layout->cv_type);
  if (step < row_bytes)
    throw std::invalid_argument("image step " + std::to_string(step) + " is less than width * pixel size = " +
                                std::to_string(row_bytes));
  if (size < static_cast<std::size_t>(height) * step)
    throw std::invalid_argument("image data has " + std::to_string(size) + " bytes, height * step = " +
                                std::to_string(static_cast<std::size_t>(height) * step));
  // A view of the message's bytes (respecting the row step), then an owning copy.
  const cv::Mat view(static_cast<int>(height), static_cast<int>(width), layout->cv_type,
                     const_cast<std::uint8_t*>(data), step);
  cv::Mat image;
  if (layout->conversion >= 0) {
    cv::cvtColor(view, image, layout->conversion);
  } else {
    image = view.clone();
  }
  const bool host_big_endian = cv::Mat(1, 1, CV_16UC1, cv::Scalar(1)).data[0] == 0;
  if (image.depth() == CV_16U && is_bigendian != host_big_endian) {
    for (int r = 0; r < image.rows; ++r) {
      auto* row = image.ptr<std::uint16_t>(r);
      for (int c = 0; c < image.cols * image.channels(); ++c)
        row[c] = static_cast<std::uint16_t>((row[c] >> 8) | (row[c] << 8));
    }
  }
  return image;
}

cv::Mat imageFromCompressed(const std::string& format, const std::vector<std::uint8_t>& data) {
  if (format.find("compressedDepth") != std::string::npos)
    throw std::invalid_argument("compressedDepth images (format '" + format + "') are not supported");
  if (data.empty()) throw std::invalid_argument("empty compressed image (format '" + format + "')");
  cv::Mat image = cv::imdecode(data, cv::IMREAD_UNCHANGED);
  if (image.empty()) throw std::invalid_argument("cannot decode the compressed image (format '" + format + "')");
  return image;
}

}  // namespace skidvio::bag
