#pragma once
/// Pyramidal Lucas-Kanade tracking of points from one (key)frame to the next,
/// with a forward-backward check and a border/mask check (docs/frontend.md
/// "Tracking").
#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

#include "frontend/frontend_options.h"
#include "frontend/image_pyramid.h"
#include "frontend/pyramidal_lucas_kanade.h"

namespace skidvio {

/// Fate of one point tracked by KltTracker.
enum class KltStatus : std::uint8_t {
  kTracked,              ///< passed every check
  kLostFlow,             ///< the forward flow did not converge (or its patch is textureless)
  kLostBorder,           ///< landed closer than border_px to the image edge, or outside the usable region
  kLostForwardBackward,  ///< tracking back missed the start by more than fb_threshold_px (or failed)
};

class KltTracker {
 public:
  /// Uses the klt_*, fb_threshold_px and border_px options. Throws
  /// std::invalid_argument when the options are unusable.
  explicit KltTracker(const FrontendOptions& options);

  /// The pyramid of a CV_8UC1 image for track(), with klt_pyramid_levels
  /// levels above the image (fewer for a small image), their gradients and
  /// borders for the KLT window, built once per image and used for both
  /// directions. Throws std::invalid_argument when `grey` is not CV_8UC1.
  void buildPyramid(const cv::Mat& grey, ImagePyramid& pyramid) const;

  /// Tracks `prev_uv` (px) from the image of `prev` into the image of `next`
  /// (both from buildPyramid, same size). On return `next_uv[i]` is the
  /// tracked position of point i (meaningful only when status[i] is
  /// kTracked). `usable` is empty or CV_8UC1 of the image size, non-zero
  /// where a tracked point may land; the image-edge margin border_px always applies.
  /// `predicted_uv`, when given (same size as prev_uv), is where the search
  /// for each point starts; otherwise it starts at prev_uv. The backward
  /// check always aims at prev_uv. Keeps its work vectors between calls, so
  /// that a keyframe allocates nothing (not thread-safe).
  void track(const ImagePyramid& prev, const ImagePyramid& next, const std::vector<cv::Point2f>& prev_uv,
             std::vector<cv::Point2f>& next_uv, std::vector<KltStatus>& status,
             const cv::Mat& usable = cv::Mat(), const std::vector<cv::Point2f>* predicted_uv = nullptr);

 private:
  bool inUsableRegion(const cv::Point2f& p, const cv::Size& size, const cv::Mat& usable) const;

  FrontendOptions options_;
  PyramidalLucasKanade lucas_kanade_;
  // Kept between calls so that a keyframe allocates none of them.
  std::vector<unsigned char> ok_;
  std::vector<std::size_t> alive_;
  std::vector<cv::Point2f> forward_, back_;
};

}  // namespace skidvio
