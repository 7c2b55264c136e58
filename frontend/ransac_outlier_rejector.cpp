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

/// Least-squares (normalized 8-point) epipolar matrix of the pairs marked in
/// `use`, with the essential constraint (two equal singular values, one
/// zero) or the fundamental one (rank 2).
Mat3 fitEpipolar(const std::vector<cv::Point2d>& xy1, const std::vector<cv::Point2d>& xy2,
                 const std::vector<unsigned char>& use, bool essential) {
  const Mat3 T1 = normalizingTransform(xy1, use), T2 = normalizingTransform(xy2, use);
  Eigen::Matrix<double, Eigen::Dynamic, 9> A(static_cast<Eigen::Index>(std::count(use.begin(), use.end(), 1)), 9);
  Eigen::Index row = 0;
  for (std::size_t i = 0; i < xy1.size(); ++i) {
    if (!use[i]) continue;
    const Vec3 a = T1 * Vec3(xy1[i].x, xy1[i].y, 1.0), b = T2 * Vec3(xy2[i].x, xy2[i].y, 1.0);
    A.row(row++) << b.x() * a.x(), b.x() * a.y(), b.x(), b.y() * a.x(), b.y() * a.y(), b.y(), a.x(), a.y(), 1.0;
  }
  const Eigen::JacobiSVD<Eigen::Matrix<double, Eigen::Dynamic, 9>> svd_a(A, Eigen::ComputeFullV);
  const Eigen::Matrix<double, 9, 1> e = svd_a.matrixV().col(8);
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
void refineInliers(const std::vector<cv::Point2d>& xy1, const std::vector<cv::Point2d>& xy2, bool essential,
                   double threshold, std::vector<unsigned char>& inlier) {
  const double threshold2 = threshold * threshold;
  for (int round = 0; round < kRefinementRounds; ++round) {
    const long count = std::count(inlier.begin(), inlier.end(), 1);
    if (count < kMinRansacPoints) return;
    const Mat3 E = fitEpipolar(xy1, xy2, inlier, essential);
    if (!E.allFinite()) return;
    std::vector<unsigned char> refined(inlier.size());
    for (std::size_t i = 0; i < xy1.size(); ++i) refined[i] = sampsonSquared(E, xy1[i], xy2[i]) <= threshold2;
    if (std::count(refined.begin(), refined.end(), 1) < count) return;
    inlier.swap(refined);
  }
}

}  // namespace

RansacOutlierRejector::RansacOutlierRejector(const FrontendOptions& options, std::shared_ptr<const CameraModel> camera)
    : options_(options), camera_(std::move(camera)) {
  const std::string problem = frontendOptionsProblem(options);
  if (!problem.empty()) throw std::invalid_argument(problem);
  if (!camera_) throw std::invalid_argument("RansacOutlierRejector: camera model is null");
  const CameraIntrinsics& k = camera_->intrinsics();
  threshold_normalized_ = options.ransac_threshold_px / (0.5 * (k.fx + k.fy));
}

RansacResult RansacOutlierRejector::classify(const std::vector<cv::Point2f>& prev_uv,
                                             const std::vector<cv::Point2f>& next_uv) const {
  if (prev_uv.size() != next_uv.size())
    throw std::invalid_argument("RansacOutlierRejector::classify: point lists differ in length");
  RansacResult result;
  result.status.assign(prev_uv.size(), RansacStatus::kInlier);

  // Normalized coordinates of the pairs that undistort; index maps back.
  std::vector<cv::Point2d> xy_prev, xy_next;
  std::vector<std::size_t> index;
  xy_prev.reserve(prev_uv.size());
  xy_next.reserve(prev_uv.size());
  index.reserve(prev_uv.size());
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
    return result;

  cv::Mat inlier_mask;
  cv::Mat model;
  try {
    if (options_.ransac_model == OutlierRejectionModel::kEssential) {
      model = cv::findEssentialMat(xy_prev, xy_next, cv::Mat::eye(3, 3, CV_64F), cv::RANSAC,
                                   options_.ransac_confidence, threshold_normalized_, kMaxRansacIterations,
                                   inlier_mask);
    } else {
      model = cv::findFundamentalMat(xy_prev, xy_next, cv::USAC_DEFAULT, threshold_normalized_,
                                     options_.ransac_confidence, kMaxRansacIterations, inlier_mask);
    }
  } catch (const cv::Exception&) {
    return result;  // degenerate configuration: keep the tracks, the filter's gating decides
  }
  if (model.empty() || inlier_mask.total() != index.size()) return result;
  result.model_fitted = true;
  const unsigned char* mask = inlier_mask.ptr<unsigned char>();
  std::vector<unsigned char> inlier(index.size());
  for (std::size_t k = 0; k < index.size(); ++k) inlier[k] = mask[k] ? 1 : 0;
  refineInliers(xy_prev, xy_next, options_.ransac_model == OutlierRejectionModel::kEssential, threshold_normalized_,
                inlier);
  for (std::size_t k = 0; k < index.size(); ++k)
    if (!inlier[k]) result.status[index[k]] = RansacStatus::kOutlier;
  return result;
}

}  // namespace skidvio
