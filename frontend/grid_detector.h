#pragma once
/// FAST corners spread over the image by a grid of cells (paper Sec.
/// vi-constraint; docs/frontend.md "Detection").
///
/// The image is divided into grid_rows x grid_cols cells; each cell holds at
/// most cellCapacity() = ceil(num_features / (rows * cols)) features,
/// counting the existing tracks in it. Candidates are taken strongest first
/// (FAST score), skipping those in a full cell, outside the usable region,
/// closer than border_px to the image edge, or closer than min_distance_px to
/// an existing track or to an already accepted corner. When that leaves the
/// frame short of num_features, FAST runs once more with fast_min_threshold.
/// FAST scans only the cells that are not full yet (after the tracks, and
/// after the first pass for the second).
#include <opencv2/core.hpp>

#include <vector>

#include "frontend/fast_corners.h"
#include "frontend/frontend_options.h"

namespace skidvio {

class GridDetector {
 public:
  /// Detector for width x height px images. Throws std::invalid_argument when
  /// the options are unusable (frontendOptionsProblem) or the size is not positive.
  GridDetector(const FrontendOptions& options, int width, int height);

  /// New corners (px, OpenCV pixel convention: centre of the top-left pixel
  /// at (0, 0)), at most num_features - existing.size(), strongest first.
  /// `grey` is CV_8UC1 of the detector's size; `usable` is empty (every
  /// pixel usable) or CV_8UC1 of the same size, non-zero where corners may
  /// lie. Throws std::invalid_argument on a wrong image type or size.
  std::vector<cv::Point2f> detect(const cv::Mat& grey, const std::vector<cv::Point2f>& existing,
                                  const cv::Mat& usable = cv::Mat());
  /// The same into `out` (cleared first; its storage is reused).
  void detect(const cv::Mat& grey, const std::vector<cv::Point2f>& existing, const cv::Mat& usable,
              std::vector<cv::Point2f>& out);

  /// Largest number of features (tracks plus new corners) one cell receives.
  int cellCapacity() const { return cell_capacity_; }
  /// Index (row * grid_cols + col) of the cell holding pixel p; p is clamped
  /// into the image.
  int cellOf(const cv::Point2f& p) const;
  int numCells() const { return rows_ * cols_; }

 private:
  /// Spatial hash of accepted points with buckets of min-distance size, for
  /// the exact minimum-distance test.
  bool farFromAll(const cv::Point2f& p) const;
  void insert(const cv::Point2f& p);
  /// FAST corners (keypoints_, unsorted) of the cells that are not yet full:
  /// the corners of a full cell would all be rejected, so only the open
  /// cells are scanned. Same corners as FAST over the whole image.
  void cornersInOpenCells(const cv::Mat& grey, int threshold);
  /// Takes candidates (sorted strongest first) into `out` until `wanted` are accepted.
  void accept(const std::vector<cv::KeyPoint>& candidates, const cv::Mat& usable, int wanted,
              std::vector<cv::Point2f>& out);

  FrontendOptions options_;
  int width_, height_;
  int rows_, cols_;
  int cell_capacity_;
  double min_distance_px_;  ///< at least 1 px, so that no two corners coincide
  int bucket_cols_, bucket_rows_;
  double bucket_size_px_;

  // Per-call scratch, kept to avoid reallocating every keyframe.
  std::vector<int> cell_count_;
  // The spatial hash as linked lists in flat storage (reserved for
  // num_features points, so inserting never allocates): bucket_head_[b] is
  // the first point of bucket b, next_[i] the one after point i, -1 ends.
  std::vector<int> bucket_head_;
  std::vector<cv::Point2f> points_;
  std::vector<int> next_;
  std::vector<cv::KeyPoint> keypoints_;
  std::vector<cv::KeyPoint> cell_keypoints_;
  FastCorners fast_;  ///< cv::FAST's corners, with kept buffers
};

}  // namespace skidvio
