#pragma once
/// The image source of the frontend: decoding a camera image file into an
/// 8-bit grey image, optional histogram equalization, and the mask of the
/// usable image region (docs/frontend.md).
///
/// This is the only part of the frontend that reads files; the tracker works
/// on images in memory.
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <string>
#include <vector>

#include "frontend/frontend_options.h"

namespace skidvio {

/// The 8-bit single-channel image of a decoded one: grey as it is, 16-bit
/// keeps its high byte, BGR and BGRA through OpenCV's BGR-to-grey weights
/// (cv::cvtColor). The one grey conversion of every image source, so an
/// image decoded from a file and the same pixels from a ROS message
/// (tools/ros) give the same grey bytes. Throws std::invalid_argument for
/// another type (e.g. floating point or two channels).
cv::Mat greyImage(const cv::Mat& image);

/// Decodes an encoded image (PNG, JPEG, any format OpenCV reads) held in
/// memory as it is stored, then greyImage: EXIF orientation is ignored
/// (calibration is of the raw sensor layout). Returns an empty Mat when the
/// bytes are not a decodable image.
cv::Mat decodeGreyImage(const std::vector<unsigned char>& encoded);

/// The 8-bit grey image of the file at `path` (decodeGreyImage of its bytes).
/// Throws InputError naming the file when it is missing, unreadable, or not a
/// decodable image.
cv::Mat loadGreyImage(const std::string& path);

/// The mask image at `path` as CV_8UC1 with 255 where features may lie (the
/// file's non-zero pixels) and 0 elsewhere (the robot's body in view).
/// Throws InputError naming the file when it cannot be loaded, when its size
/// is not width x height px, or when it masks out every pixel.
cv::Mat loadMask(const std::string& path, int width, int height);

/// Histogram equalization of 8-bit grey images (FrontendOptions::equalization).
/// Holds the CLAHE object, so one equalizer serves a whole image stream; not
/// thread-safe (cv::CLAHE keeps buffers).
class ImageEqualizer {
 public:
  /// clahe_clip_limit > 0 and clahe_tile_size >= 1 are used by kClahe only.
  /// Throws std::invalid_argument on a bad clip limit or tile size.
  ImageEqualizer(EqualizationMode mode, double clahe_clip_limit, int clahe_tile_size);
  explicit ImageEqualizer(const FrontendOptions& options)
      : ImageEqualizer(options.equalization, options.clahe_clip_limit, options.clahe_tile_size) {}

  EqualizationMode mode() const { return mode_; }

  /// The equalized image (a new Mat; for kNone, `grey` itself, not a copy).
  /// `grey` must be CV_8UC1 (std::invalid_argument otherwise).
  cv::Mat apply(const cv::Mat& grey);

 private:
  EqualizationMode mode_;
  cv::Ptr<cv::CLAHE> clahe_;
};

/// Loads the frames of an image stream: decode to grey, check the size
/// against the camera's, equalize.
class ImageLoader {
 public:
  /// expected_width/height (px) are the camera resolution; 0 accepts any size.
  explicit ImageLoader(const FrontendOptions& options, int expected_width = 0, int expected_height = 0);

  /// The grey, equalized image of the file at `path`. Throws InputError naming
  /// the file when it cannot be loaded or its size is not the expected one.
  cv::Mat load(const std::string& path) { return prepare(loadGreyImage(path), path); }

  /// The same for an 8-bit grey image already in memory (greyImage): the size
  /// check (InputError naming `source`, e.g. a file or a topic) and equalization.
  cv::Mat prepare(const cv::Mat& grey, const std::string& source);

 private:
  ImageEqualizer equalizer_;
  int expected_width_, expected_height_;
};

}  // namespace skidvio
