#pragma once
/// Pyramidal Lucas-Kanade in Bouguet's formulation, as
/// cv::calcOpticalFlowPyrLK computes it: per level, coarse to fine, a
/// square window around the point, the Scharr gradients of the first image
/// (inverse compositional: the 2x2 normal matrix is built once per level),
/// an iterative solve with bilinear interpolation in fixed point (14-bit
/// weights, 5 fractional bits of intensity), the minimum-eigenvalue test,
/// and OpenCV's stopping rules. Its buffers are kept, so tracking allocates
/// nothing. test/frontend/pyramidal_lucas_kanade_test.cpp compares it with
/// cv::calcOpticalFlowPyrLK.
#include <opencv2/core.hpp>

#include <vector>

#include "frontend/image_pyramid.h"

namespace skidvio {

class PyramidalLucasKanade {
 public:
  /// `window_px` odd, at least 3; at most `max_iterations` per level; a level
  /// stops when the update is no longer than `epsilon_px`. Throws
  /// std::invalid_argument when they are unusable.
  PyramidalLucasKanade(int window_px, int max_iterations, double epsilon_px);

  /// Tracks `from_uv` (px) from `from` into `to` (pyramids of this window,
  /// same image size) over levels `max_level` (lowered to what both have)
  /// to 0. When `start_at_to_uv`, the search for point i starts at to_uv[i]
  /// (cv::OPTFLOW_USE_INITIAL_FLOW), otherwise at from_uv[i]. On return
  /// to_uv[i] is where it ended and found[i] is 0 where cv::calcOpticalFlowPyrLK
  /// (asked for errors) gives status 0: on the full image the window left
  /// the image, or its patch is textureless (smallest eigenvalue of the
  /// normal matrix per window pixel below 1e-4), or the final window is
  /// outside the image. Not thread-safe.
  void track(const ImagePyramid& from, const ImagePyramid& to, const std::vector<cv::Point2f>& from_uv,
             std::vector<cv::Point2f>& to_uv, int max_level, bool start_at_to_uv, std::vector<unsigned char>& found);

 private:
  /// One level: moves `to_pt` (the window's centre at this level's scale)
  /// to where the window around `from_pt` in `from` matches `to`. False when
  /// the window is outside the image (at either end) or textureless.
  bool trackLevel(const ImagePyramid& from, const ImagePyramid& to, int level, cv::Point2f from_pt,
                  cv::Point2f& to_pt);
  /// The window of `from` with top-left corner `origin` (sub-pixel):
  /// intensities and gradients into the patch buffers; returns the normal
  /// matrix (A11, A12, A22).
  cv::Vec3f samplePatch(const ImagePyramid& from, int level, cv::Point2f origin);
  /// Sum over the window of (J - I) * (dx, dy) for the window of `to` with
  /// top-left corner `origin` (sub-pixel).
  cv::Vec2f mismatch(const cv::Mat& to, cv::Point2f origin) const;

  int window_px_;
  int max_iterations_;
  double epsilon2_px2_;
  int chunks_;  ///< vectors of ImagePyramid::kLanes per window row
  // The patch of the first image, vector-major: chunk c, row y at
  // (c * window_px_ + y) * kLanes; lanes past the window's width are zero.
  std::vector<short> patch_, patch_dx_, patch_dy_;
  std::vector<short> last_lanes_;  ///< -1 for the lanes of the last chunk inside the window, else 0
};

}  // namespace skidvio
