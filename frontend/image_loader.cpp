#include "frontend/image_loader.h"

#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "core/error.h"

namespace skidvio {

namespace {

std::string sizeText(int width, int height) { return std::to_string(width) + " x " + std::to_string(height) + " px"; }

}  // namespace

cv::Mat decodeGreyImage(const std::vector<unsigned char>& encoded) {
  if (encoded.empty()) return cv::Mat();
  // cv::imdecode reads from memory, so OpenCV never logs about the file path;
  // a failed decode is just an empty result.
  cv::Mat grey;
  try {
    grey = cv::imdecode(encoded, cv::IMREAD_GRAYSCALE | cv::IMREAD_IGNORE_ORIENTATION);
  } catch (const cv::Exception&) {
    return cv::Mat();
  }
  if (grey.empty()) return grey;
  if (grey.type() != CV_8UC1) {  // defensive: IMREAD_GRAYSCALE already gives 8 bits
    cv::Mat converted;
    grey.convertTo(converted, CV_8U, grey.depth() == CV_16U ? 1.0 / 256.0 : 1.0);
    grey = converted;
  }
  return grey;
}

cv::Mat loadGreyImage(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path, "image file does not exist");
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, "is a directory, not an image file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open image file");
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.empty()) throw InputError(path, "image file is empty");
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

cv::Mat ImageLoader::load(const std::string& path) {
  const cv::Mat grey = loadGreyImage(path);
  if ((expected_width_ > 0 && grey.cols != expected_width_) || (expected_height_ > 0 && grey.rows != expected_height_)) {
    throw InputError(path, "image is " + sizeText(grey.cols, grey.rows) + ", the camera resolution is " +
                               sizeText(expected_width_, expected_height_));
  }
  return equalizer_.apply(grey);
}

}  // namespace skidvio
