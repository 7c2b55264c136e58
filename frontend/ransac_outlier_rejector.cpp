#include "frontend/ransac_outlier_rejector.h"

#include <opencv2/calib3d.hpp>

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace skidvio {

namespace {

/// RANSAC iteration cap; adaptive termination stops far earlier at usual
/// inlier ratios (about 20 iterations at 90 % inliers, 5-point model).
constexpr int kMaxRansacIterations = 1000;

/// Refinement rounds after RANSAC (local optimization, see refineInliers).
constexpr int kRefinementRounds = 2;

/// Squared Sampson distance of the pair (x1, x2) to the epipolar geometry E
/// (normalized units): (x2^T E x1)^2 / (|(E x1)_12|^2 + |(E^T x2)_12|^2).
double sampsonSquared(const Mat3& E, const cv::Point2d& a, const cv::Point2d& b) {
  const Vec3 x1(a.x, a.y, 1.0), x2(b.x, b.y, 1.0);
  const Vec3 Ex1 = E * x1, Etx2 = E.transpose() * x2;
  const double num = x2.dot(Ex1);
  const double den = Ex1.head<2>().squaredNorm() + Etx2.head<2>().squaredNorm();
  return den > 0.0 ? num * num / den : std::numeric_limits<double>::infinity();
}

/// Hartley normalization of points: centroid to 0, mean distance sqrt(2).
Mat3 normalizingTransform(const std::vector<cv::Point2d>& points, const std::vector<unsigned char>& use) {
  double cx = 0.0, cy = 0.0, n = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (use[i]) cx += points[i].x, cy += points[i].y, n += 1.0;
  cx /= n;
  cy /= n;
  double d = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (use[i]) d += std::hypot(points[i].x - cx, points[i].y - cy);
  const double s = d > 0.0 ? std::sqrt(2.0) * n / d : 1.0;
  Mat3 T;
  T << s, 0.0, -s * cx, 0.0, s, -s * cy, 0.0, 0.0, 1.0;
  return T;
}

}  // namespace

RansacOutlierRejector::RansacOutlierRejector(const FrontendOptions& options, std::shared_ptr<const CameraModel> camera)
    : options_(options), camera_(std::move(camera)) {
  const std::string problem = frontendOptionsProblem(options);
  if (!problem.empty()) throw std::invalid_argument(problem);
  if (!camera_) throw std::invalid_argument("RansacOutlierRejector: camera model is null");
  const CameraIntrinsics& k = camera_->intrinsics();
  threshold_normalized_ = options.ransac_threshold_px / (0.5 * (k.fx + k.fy));
  const std::size_t n = static_cast<std::size_t>(options.num_features);  // the usual pair count
  for (auto* v : {&xy_prev_, &xy_next_}) v->reserve(n);
  index_.reserve(n);
  for (auto* v : {&ransac_mask_, &inlier_, &refined_}) v->reserve(n);
}

Mat3 RansacOutlierRejector::fitEpipolar(const std::vector<unsigned char>& use, bool essential) {
  const std::vector<cv::Point2d>& xy1 = xy_prev_;
  const std::vector<cv::Point2d>& xy2 = xy_next_;
  const Mat3 T1 = normalizingTransform(xy1, use), T2 = normalizingTransform(xy2, use);
  // Kept: A and the SVD reallocate only when the number of pairs changes.
  A_.resize(static_cast<Eigen::Index>(std::count(use.begin(), use.end(), 1)), 9);
  Eigen::Index row = 0;
  for (std::size_t i = 0; i < xy1.size(); ++i) {
    if (!use[i]) continue;
    const Vec3 a = T1 * Vec3(xy1[i].x, xy1[i].y, 1.0), b = T2 * Vec3(xy2[i].x, xy2[i].y, 1.0);
    A_.row(row++) << b.x() * a.x(), b.x() * a.y(), b.x(), b.y() * a.x(), b.y() * a.y(), b.y(), a.x(), a.y(), 1.0;
  }
  svd_a_.compute(A_, Eigen::ComputeFullV);
  const Eigen::Matrix<double, 9, 1> e = svd_a_.matrixV().col(8);
  Mat3 E_normalized;
  E_normalized << e(0), e(1), e(2), e(3), e(4), e(5), e(6), e(7), e(8);
  Mat3 E = T2.transpose() * E_normalized * T1;
  const Eigen::JacobiSVD<Mat3> svd(E, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Vec3 sigma = svd.singularValues();
  if (essential) {
    const double mean = 0.5 * (sigma(0) + sigma(1));
    sigma = Vec3(mean, mean, 0.0);
  } else {
    sigma(2) = 0.0;
  }
  return svd.matrixU() * sigma.asDiagonal() * svd.matrixV().transpose();
}

/// Local optimization of a RANSAC result (as in LO-RANSAC): refit the model
/// to all inliers by least squares and re-classify with the Sampson
/// distance; keep the new classification only when it has at least as many
/// inliers. The minimal-sample model RANSAC scores with is noisy, so without
/// this a few true pairs near the threshold are rejected.
void RansacOutlierRejector::refineInliers(bool essential) {
  const double threshold2 = threshold_normalized_ * threshold_normalized_;
  for (int round = 0; round < kRefinementRounds; ++round) {
    const long count = std::count(inlier_.begin(), inlier_.end(), 1);
    if (count < kMinRansacPoints) return;
    const Mat3 E = fitEpipolar(inlier_, essential);
    if (!E.allFinite()) return;
    refined_.resize(inlier_.size());
    for (std::size_t i = 0; i < xy_prev_.size(); ++i)
      refined_[i] = sampsonSquared(E, xy_prev_[i], xy_next_[i]) <= threshold2;
    if (std::count(refined_.begin(), refined_.end(), 1) < count) return;
    inlier_.swap(refined_);
  }
}

RansacResult RansacOutlierRejector::classify(const std::vector<cv::Point2f>& prev_uv,
                                             const std::vector<cv::Point2f>& next_uv) {
  RansacResult result;
  classify(prev_uv, next_uv, result);
  return result;
}

void RansacOutlierRejector::classify(const std::vector<cv::Point2f>& prev_uv, const std::vector<cv::Point2f>& next_uv,
                                     RansacResult& result) {
  if (prev_uv.size() != next_uv.size())
    throw std::invalid_argument("RansacOutlierRejector::classify: point lists differ in length");
  result.status.assign(prev_uv.size(), RansacStatus::kInlier);
  result.model_fitted = false;

  // Normalized coordinates of the pairs that undistort; index maps back.
  std::vector<cv::Point2d>& xy_prev = xy_prev_;
  std::vector<cv::Point2d>& xy_next = xy_next_;
  std::vector<std::size_t>& index = index_;
  xy_prev.clear();
  xy_next.clear();
  index.clear();
  for (std::size_t i = 0; i < prev_uv.size(); ++i) {
    const std::optional<Vec2> a = camera_->undistort(Vec2(prev_uv[i].x, prev_uv[i].y));
    const std::optional<Vec2> b = camera_->undistort(Vec2(next_uv[i].x, next_uv[i].y));
    if (!a || !b) {
      result.status[i] = RansacStatus::kUndistortFailed;
      continue;
    }
    xy_prev.emplace_back(a->x(), a->y());
    xy_next.emplace_back(b->x(), b->y());
    index.push_back(i);
  }
  if (options_.ransac_model == OutlierRejectionModel::kNone || static_cast<int>(index.size()) < kMinRansacPoints)
    return;

  // The mask is a kept vector: OpenCV resizes it in place, where a cv::Mat
  // of another length would be reallocated every frame.
  ransac_mask_.clear();
  cv::Mat model;
  try {
    if (options_.ransac_model == OutlierRejectionModel::kEssential) {
      model = cv::findEssentialMat(xy_prev, xy_next, identity_, cv::RANSAC, options_.ransac_confidence,
                                   threshold_normalized_, kMaxRansacIterations, ransac_mask_);
    } else {
      model = cv::findFundamentalMat(xy_prev, xy_next, cv::USAC_DEFAULT, threshold_normalized_,
                                     options_.ransac_confidence, kMaxRansacIterations, ransac_mask_);
    }
  } catch (const cv::Exception&) {
    return;  // degenerate configuration: keep the tracks, the filter's gating decides
  }
  if (model.empty() || ransac_mask_.size() != index.size()) return;
  result.model_fitted = true;
  inlier_.resize(index.size());
  for (std::size_t k = 0; k < index.size(); ++k) inlier_[k] = ransac_mask_[k] ? 1 : 0;
  refineInliers(options_.ransac_model == OutlierRejectionModel::kEssential);
  for (std::size_t k = 0; k < index.size(); ++k)
    if (!inlier_[k]) result.status[index[k]] = RansacStatus::kOutlier;
}

}  // namespace skidvio
