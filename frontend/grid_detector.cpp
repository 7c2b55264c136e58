#include "frontend/grid_detector.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace skidvio {

namespace {

/// Buckets of the spatial hash are at least this large (px), so that a small
/// min_distance_px does not create a bucket per pixel.
constexpr double kMinBucketSizePx = 16.0;

/// Strongest first; FAST scores are integers, so ties are broken by position
/// to make the order independent of the order FAST found the corners in.
bool strongerFirst(const cv::KeyPoint& a, const cv::KeyPoint& b) {
  if (a.response != b.response) return a.response > b.response;
  if (a.pt.y != b.pt.y) return a.pt.y < b.pt.y;
  return a.pt.x < b.pt.x;
}

}  // namespace

GridDetector::GridDetector(const FrontendOptions& options, int width, int height)
    : options_(options), width_(width), height_(height), rows_(options.grid_rows), cols_(options.grid_cols) {
  const std::string problem = frontendOptionsProblem(options);
  if (!problem.empty()) throw std::invalid_argument(problem);
  if (width <= 0 || height <= 0) throw std::invalid_argument("GridDetector: image size must be positive");
  const int cells = rows_ * cols_;
  cell_capacity_ = (options.num_features + cells - 1) / cells;
  min_distance_px_ = std::max(options.min_distance_px, 1.0);
  bucket_size_px_ = std::max(min_distance_px_, kMinBucketSizePx);
  bucket_cols_ = static_cast<int>(std::ceil(width / bucket_size_px_));
  bucket_rows_ = static_cast<int>(std::ceil(height / bucket_size_px_));
  bucket_head_.resize(static_cast<std::size_t>(bucket_cols_ * bucket_rows_));
  points_.reserve(static_cast<std::size_t>(options.num_features));
  next_.reserve(static_cast<std::size_t>(options.num_features));
  cell_count_.resize(static_cast<std::size_t>(cells));
}

int GridDetector::cellOf(const cv::Point2f& p) const {
  const int col = std::clamp(static_cast<int>(std::floor(p.x * cols_ / width_)), 0, cols_ - 1);
  const int row = std::clamp(static_cast<int>(std::floor(p.y * rows_ / height_)), 0, rows_ - 1);
  return row * cols_ + col;
}

bool GridDetector::farFromAll(const cv::Point2f& p) const {
  const int bc = std::clamp(static_cast<int>(p.x / bucket_size_px_), 0, bucket_cols_ - 1);
  const int br = std::clamp(static_cast<int>(p.y / bucket_size_px_), 0, bucket_rows_ - 1);
  const double d2_min = min_distance_px_ * min_distance_px_;
  for (int r = std::max(br - 1, 0); r <= std::min(br + 1, bucket_rows_ - 1); ++r) {
    for (int c = std::max(bc - 1, 0); c <= std::min(bc + 1, bucket_cols_ - 1); ++c) {
      for (int i = bucket_head_[static_cast<std::size_t>(r * bucket_cols_ + c)]; i >= 0;
           i = next_[static_cast<std::size_t>(i)]) {
        const cv::Point2f& q = points_[static_cast<std::size_t>(i)];
        const double dx = p.x - q.x, dy = p.y - q.y;
        if (dx * dx + dy * dy < d2_min) return false;
      }
    }
  }
  return true;
}

void GridDetector::insert(const cv::Point2f& p) {
  const int bc = std::clamp(static_cast<int>(p.x / bucket_size_px_), 0, bucket_cols_ - 1);
  const int br = std::clamp(static_cast<int>(p.y / bucket_size_px_), 0, bucket_rows_ - 1);
  int& head = bucket_head_[static_cast<std::size_t>(br * bucket_cols_ + bc)];
  next_.push_back(head);
  head = static_cast<int>(points_.size());
  points_.push_back(p);
}

void GridDetector::accept(const std::vector<cv::KeyPoint>& candidates, const cv::Mat& usable, int wanted,
                          std::vector<cv::Point2f>& out) {
  const double border = options_.border_px;
  const double u_max = width_ - 1 - border, v_max = height_ - 1 - border;
  for (const cv::KeyPoint& kp : candidates) {
    if (static_cast<int>(out.size()) >= wanted) return;
    const cv::Point2f& p = kp.pt;
    if (p.x < border || p.y < border || p.x > u_max || p.y > v_max) continue;
    int& count = cell_count_[static_cast<std::size_t>(cellOf(p))];
    if (count >= cell_capacity_) continue;
    if (!usable.empty() && usable.at<unsigned char>(cvRound(p.y), cvRound(p.x)) == 0) continue;
    if (!farFromAll(p)) continue;
    ++count;
    insert(p);
    out.push_back(p);
  }
}

std::vector<cv::Point2f> GridDetector::detect(const cv::Mat& grey, const std::vector<cv::Point2f>& existing,
                                              const cv::Mat& usable) {
  std::vector<cv::Point2f> out;
  detect(grey, existing, usable, out);
  return out;
}

void GridDetector::detect(const cv::Mat& grey, const std::vector<cv::Point2f>& existing, const cv::Mat& usable,
                          std::vector<cv::Point2f>& out) {
  if (grey.type() != CV_8UC1 || grey.cols != width_ || grey.rows != height_)
    throw std::invalid_argument("GridDetector::detect: image must be CV_8UC1 of the detector's size");
  if (!usable.empty() && (usable.type() != CV_8UC1 || usable.size() != grey.size()))
    throw std::invalid_argument("GridDetector::detect: usable mask must be CV_8UC1 of the image size");

  out.clear();
  const int wanted = options_.num_features - static_cast<int>(existing.size());
  if (wanted <= 0) return;

  std::fill(cell_count_.begin(), cell_count_.end(), 0);
  std::fill(bucket_head_.begin(), bucket_head_.end(), -1);
  points_.clear();
  next_.clear();
  for (const cv::Point2f& p : existing) {
    ++cell_count_[static_cast<std::size_t>(cellOf(p))];
    insert(p);
  }
  out.reserve(static_cast<std::size_t>(options_.num_features));  // once: at most num_features - existing

  cornersInOpenCells(grey, options_.fast_threshold);
  std::sort(keypoints_.begin(), keypoints_.end(), strongerFirst);
  accept(keypoints_, usable, wanted, out);

  if (static_cast<int>(out.size()) < wanted && options_.fast_min_threshold < options_.fast_threshold) {
    // Corners already accepted are rejected again by the distance test.
    cornersInOpenCells(grey, options_.fast_min_threshold);
    std::sort(keypoints_.begin(), keypoints_.end(), strongerFirst);
    accept(keypoints_, usable, wanted, out);
  }
}

void GridDetector::cornersInOpenCells(const cv::Mat& grey, int threshold) {
  keypoints_.clear();
  const auto open = [&](int row, int col) {
    return cell_count_[static_cast<std::size_t>(row * cols_ + col)] < cell_capacity_;
  };
  for (int row = 0; row < rows_; ++row) {
    for (int col = 0; col < cols_;) {
      if (!open(row, col)) {
        ++col;
        continue;
      }
      // One FAST call for each run of open cells in the row [col, end).
      int end = col + 1;
      while (end < cols_ && open(row, end)) ++end;
      // The cells' pixels (cellOf's floor(x * cols / width)) plus a margin:
      // FAST's circle has radius 3 and non-maximum suppression looks one
      // pixel further, so with 4 px the corners inside the cells and their
      // scores are exactly those of FAST over the whole image.
      constexpr int kMarginPx = 4;
      const int x0 = std::max(col * width_ / cols_ - kMarginPx, 0);
      const int x1 = std::min((end * width_ + cols_ - 1) / cols_ + kMarginPx, width_);
      const int y0 = std::max(row * height_ / rows_ - kMarginPx, 0);
      const int y1 = std::min(((row + 1) * height_ + rows_ - 1) / rows_ + kMarginPx, height_);
      fast_.detect(grey(cv::Rect(x0, y0, x1 - x0, y1 - y0)), threshold, cell_keypoints_);
      for (cv::KeyPoint& kp : cell_keypoints_) {
        kp.pt.x += static_cast<float>(x0);
        kp.pt.y += static_cast<float>(y0);
        const int cell = cellOf(kp.pt);
        if (cell / cols_ == row && cell % cols_ >= col && cell % cols_ < end) keypoints_.push_back(kp);
      }
      col = end;
    }
  }
}

}  // namespace skidvio
