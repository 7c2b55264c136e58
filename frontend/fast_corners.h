#pragma once
/// FAST-9 corners (Rosten and Drummond; a 16-pixel circle of radius 3, nine
/// contiguous pixels all brighter or all darker than the centre by more than
/// the threshold) with 3x3 non-maximum suppression: the corners and scores of
/// cv::FAST(grey, keypoints, threshold, true), with its buffers kept between
/// calls (cv::FAST allocates about nine blocks per call; docs/library.md
/// "Memory"). test/frontend/fast_corners_test.cpp compares the two.
#include <opencv2/core.hpp>

#include <vector>

namespace skidvio {

class FastCorners {
 public:
  /// The corners of `grey` (CV_8UC1, a ROI too: only its own pixels are
  /// read) into `corners`, cleared first: pt in grey's pixels (integers),
  /// response the FAST score (the largest threshold at which the pixel is
  /// still a corner), size 7, as cv::FAST gives them, in row-major order.
  /// `threshold` is clamped to 0..255. Throws std::invalid_argument when
  /// `grey` is not CV_8UC1.
  void detect(const cv::Mat& grey, int threshold, std::vector<cv::KeyPoint>& corners);

 private:
  // Three rows of scores (0: no corner) and of the corners' columns, a ring
  // over the image rows: suppression compares a row with its two neighbours.
  std::vector<unsigned char> scores_;
  std::vector<int> columns_;
};

}  // namespace skidvio
