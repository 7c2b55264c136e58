#include "frontend/image_loader.h"

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <cstdint>
#include <iterator>
#include <stdexcept>

#include "core/error.h"
#include "frontend/encoded_image_size.h"

namespace skidvio {

namespace {

std::string sizeText(int width, int height) { return std::to_string(width) + " x " + std::to_string(height) + " px"; }

// A PNG cut short (the usual damage: a copy or a recording that stopped)
// has no IEND chunk at its end. Caught here, libpng never sees it and never
// prints "PNG input buffer is incomplete" to stderr for each such frame.
bool truncatedPng(const std::vector<unsigned char>& bytes) {
  static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  static const unsigned char kIend[8] = {'I', 'E', 'N', 'D', 0xae, 0x42, 0x60, 0x82};
  if (bytes.size() < 8 || !std::equal(kSignature, kSignature + 8, bytes.begin())) return false;  // not a PNG
  return bytes.size() < 16 || !std::equal(kIend, kIend + 8, bytes.end() - 8);
}

bool tooLarge(const cv::Size& size) { return static_cast<double>(size.width) * size.height > kMaxImagePixels; }

}  // namespace

cv::Mat greyImage(const cv::Mat& image) {
  cv::Mat bytes = image;
  if (image.depth() == CV_16U) {
    // The high byte, truncated (not rounded: 0xffff stays 255, as libpng's strip_16).
    bytes.create(image.size(), CV_MAKETYPE(CV_8U, image.channels()));
    const int n = image.cols * image.channels();
    for (int r = 0; r < image.rows; ++r) {
      const std::uint16_t* in = image.ptr<std::uint16_t>(r);
      std::uint8_t* out = bytes.ptr<std::uint8_t>(r);
      for (int c = 0; c < n; ++c) out[c] = static_cast<std::uint8_t>(in[c] >> 8);
    }
  } else if (image.depth() != CV_8U) {
    throw std::invalid_argument("greyImage: expected an 8- or 16-bit image, got OpenCV depth " +
                                std::to_string(image.depth()));
  }
  cv::Mat grey;
  switch (bytes.channels()) {
    case 1: return bytes;
    case 3: cv::cvtColor(bytes, grey, cv::COLOR_BGR2GRAY); return grey;
    case 4: cv::cvtColor(bytes, grey, cv::COLOR_BGRA2GRAY); return grey;
    default:
      throw std::invalid_argument("greyImage: expected 1, 3 or 4 channels, got " + std::to_string(bytes.channels()));
  }
}

cv::Mat decodeGreyImage(const std::vector<unsigned char>& encoded) {
  if (encoded.empty()) return cv::Mat();
  if (const auto size = encodedImageSize(encoded); size && tooLarge(*size)) return cv::Mat();
  if (truncatedPng(encoded)) return cv::Mat();  // a message cut short, too (ROS CompressedImage): no libpng stderr
  // cv::imdecode reads from memory, so OpenCV never logs about the file path;
  // a failed decode is just an empty result. Decoded as stored, so that the
  // grey conversion is greyImage's, whatever the source.
  cv::Mat image;
  try {
    image = cv::imdecode(encoded, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
    return cv::Mat();
  }
  if (image.empty()) return image;
  try {
    return greyImage(image);
  } catch (const std::invalid_argument&) {
    return cv::Mat();
  }
}

cv::Mat loadGreyImage(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path, "image file does not exist");
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, "is a directory, not an image file");
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw InputError(path, "cannot open image file");
  // Sized from the file: one allocation, where reading through stream
  // iterators grows the vector ~19 times for a 150 kB PNG.
  std::vector<unsigned char> bytes;
  const std::streamoff file_size = in.tellg();
  if (file_size > 0 && in.seekg(0)) {
    bytes.resize(static_cast<std::size_t>(file_size));
    in.read(reinterpret_cast<char*>(bytes.data()), file_size);
    bytes.resize(static_cast<std::size_t>(in.gcount()));
  } else {  // no size (not a regular file): what the stream gives
    in.clear();
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  if (bytes.empty()) throw InputError(path, "image file is empty");
  if (const auto size = encodedImageSize(bytes); size && tooLarge(*size))
    throw InputError(path, "the image header states " + sizeText(size->width, size->height) + ", more than the " +
                               std::to_string(static_cast<long>(kMaxImagePixels / (1024 * 1024))) +
                               " Mpx an image may have (a damaged file?)");
  if (truncatedPng(bytes)) throw InputError(path, "truncated PNG (no IEND chunk at its end)");
  cv::Mat grey = decodeGreyImage(bytes);
  if (grey.empty()) throw InputError(path, "cannot decode image (not a PNG, JPEG or other OpenCV-readable image)");
  return grey;
}

cv::Mat loadMask(const std::string& path, int width, int height) {
  const cv::Mat grey = loadGreyImage(path);
  if (grey.cols != width || grey.rows != height) {
    throw InputError(path, "mask image is " + sizeText(grey.cols, grey.rows) + ", the camera images are " +
                               sizeText(width, height));
  }
  cv::Mat mask;
  cv::compare(grey, 0, mask, cv::CMP_GT);  // 255 where usable
  if (cv::countNonZero(mask) == 0) {
    throw InputError(path, "mask image is zero everywhere: no pixel is usable (non-zero pixels are usable)");
  }
  return mask;
}

ImageEqualizer::ImageEqualizer(EqualizationMode mode, double clahe_clip_limit, int clahe_tile_size) : mode_(mode) {
  if (mode_ == EqualizationMode::kClahe) {
    if (!(clahe_clip_limit > 0.0)) throw std::invalid_argument("CLAHE clip limit must be positive");
    if (clahe_tile_size < 1) throw std::invalid_argument("CLAHE tile size must be at least 1");
    clahe_ = cv::createCLAHE(clahe_clip_limit, cv::Size(clahe_tile_size, clahe_tile_size));
  }
}

cv::Mat ImageEqualizer::apply(const cv::Mat& grey) {
  if (grey.type() != CV_8UC1) throw std::invalid_argument("ImageEqualizer: image must be 8-bit grey (CV_8UC1)");
  cv::Mat out;
  switch (mode_) {
    case EqualizationMode::kNone:
      return grey;
    case EqualizationMode::kGlobal:
      cv::equalizeHist(grey, out);
      return out;
    case EqualizationMode::kClahe:
      clahe_->apply(grey, out);
      return out;
  }
  return grey;
}

ImageLoader::ImageLoader(const FrontendOptions& options, int expected_width, int expected_height)
    : equalizer_(options), expected_width_(expected_width), expected_height_(expected_height) {}

cv::Mat ImageLoader::prepare(const cv::Mat& grey, const std::string& source) {
  if ((expected_width_ > 0 && grey.cols != expected_width_) || (expected_height_ > 0 && grey.rows != expected_height_)) {
    throw InputError(source, "image is " + sizeText(grey.cols, grey.rows) + ", the camera resolution is " +
                                 sizeText(expected_width_, expected_height_));
  }
  return equalizer_.apply(grey);
}

}  // namespace skidvio
