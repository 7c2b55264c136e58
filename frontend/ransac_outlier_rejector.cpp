#include "frontend/ransac_outlier_rejector.h"

#include <opencv2/calib3d.hpp>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include "frontend/five_point_solver.h"

namespace skidvio {

namespace {

/// RANSAC iteration cap; adaptive termination stops far earlier at usual
/// inlier ratios (8 iterations at 90 % inliers with 5-point samples, 0.999).
constexpr int kMaxRansacIterations = 1000;

/// Pairs in a minimal sample of the essential matrix (fivePointEssential).
constexpr int kSampleSize = 5;

/// The sampler's seed, the same on every call.
constexpr std::uint32_t kRansacSeed = 0x5eed2101u;

using Vec9 = Eigen::Matrix<double, 9, 1>;

/// E of the Hartley-normalized solution e (row major), back in the
/// coordinates of the pairs, with the essential constraint (singular values
/// (s, s, 0), s their mean) or the fundamental one (rank 2).
Mat3 epipolarFromNormalized(const Vec9& e, const Mat3& T1, const Mat3& T2, bool essential) {
  Mat3 E_normalized;
  E_normalized << e(0), e(1), e(2), e(3), e(4), e(5), e(6), e(7), e(8);
  const Mat3 E = T2.transpose() * E_normalized * T1;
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

/// RANSAC's iterations for `confidence` at the inlier ratio w: log(1 -
/// confidence) / log(1 - w^5), at most kMaxRansacIterations (as OpenCV's
/// RANSACUpdateNumIters).
int iterationsFor(double confidence, double w) {
  const double num = std::log(std::max(1.0 - confidence, std::numeric_limits<double>::min()));
  const double denom = 1.0 - std::pow(w, kSampleSize);
  if (denom < std::numeric_limits<double>::min()) return 0;
  const double log_denom = std::log(denom);
  if (log_denom >= 0.0 || -num >= kMaxRansacIterations * -log_denom) return kMaxRansacIterations;
  return static_cast<int>(std::lround(num / log_denom));
}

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
  for (auto* v : {&ransac_mask_, &inlier_, &candidate_, &refined_}) v->reserve(n);
}

Mat3 RansacOutlierRejector::fitEpipolar(const std::vector<unsigned char>& use, bool essential) const {
  const Mat3 T1 = normalizingTransform(xy_prev_, use), T2 = normalizingTransform(xy_next_, use);
  // The 9 x 9 normal matrix A^T A of the constraint rows (Hartley-normalized
  // data keep it well conditioned); its eigenvector of the smallest
  // eigenvalue is A's least singular vector. Fixed size: nothing allocates.
  Eigen::Matrix<double, 9, 9> AtA = Eigen::Matrix<double, 9, 9>::Zero();
  for (std::size_t i = 0; i < xy_prev_.size(); ++i) {
    if (!use[i]) continue;
    const Vec3 a = T1 * Vec3(xy_prev_[i].x, xy_prev_[i].y, 1.0), b = T2 * Vec3(xy_next_[i].x, xy_next_[i].y, 1.0);
    Vec9 row;
    row << b.x() * a.x(), b.x() * a.y(), b.x(), b.y() * a.x(), b.y() * a.y(), b.y(), a.x(), a.y(), 1.0;
    AtA.selfadjointView<Eigen::Lower>().rankUpdate(row);
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 9, 9>> eigen(AtA);
  return epipolarFromNormalized(eigen.eigenvectors().col(0), T1, T2, essential);
}

int RansacOutlierRejector::classifyPairs(const Mat3& E, std::vector<unsigned char>& mask, double* cost) const {
  const double threshold2 = threshold_normalized_ * threshold_normalized_;
  mask.resize(xy_prev_.size());
  int count = 0;
  double sum = 0.0;
  for (std::size_t i = 0; i < xy_prev_.size(); ++i) {
    const double d2 = sampsonSquared(E, xy_prev_[i], xy_next_[i]);
    mask[i] = d2 <= threshold2;
    count += mask[i];
    sum += std::min(d2, threshold2);
  }
  if (cost) *cost = sum;
  return count;
}

bool RansacOutlierRejector::sampleConsensus() {
  const std::size_t n = xy_prev_.size();
  rng_.seed(kRansacSeed);
  int best = 0, iterations = kMaxRansacIterations;
  double best_cost = std::numeric_limits<double>::infinity();
  std::array<std::uint32_t, kSampleSize> sample;
  std::array<Vec2, kSampleSize> a, b;
  std::array<Mat3, 10> models;
  for (int it = 0; it < iterations; ++it) {
    // kSampleSize distinct pairs; rng_() * n >> 32 maps a draw to [0, n) the
    // same way with every standard library.
    for (std::size_t k = 0; k < sample.size(); ++k) {
      std::uint32_t pick;
      do {
        pick = static_cast<std::uint32_t>((static_cast<std::uint64_t>(rng_()) * n) >> 32);
      } while (std::find(sample.begin(), sample.begin() + k, pick) != sample.begin() + k);
      sample[k] = pick;
      a[k] = Vec2(xy_prev_[pick].x, xy_prev_[pick].y);
      b[k] = Vec2(xy_next_[pick].x, xy_next_[pick].y);
    }
    const int num_models = fivePointEssential(a, b, models);
    for (int k = 0; k < num_models; ++k) {
      double cost;
      const int count = classifyPairs(models[static_cast<std::size_t>(k)], candidate_, &cost);
      if (cost >= best_cost) continue;
      best_cost = cost;
      best = count;
      inlier_.swap(candidate_);
      iterations = std::min(iterations, iterationsFor(options_.ransac_confidence, static_cast<double>(best) / n));
    }
  }
  return best >= kSampleSize;
}

/// Local optimization of a RANSAC result (as in LO-RANSAC): refit the model
/// to all inliers by least squares and re-classify with the Sampson
/// distance; keep the new classification only when it has at least as many
/// inliers. The minimal-sample model RANSAC scores with is noisy, so without
/// this a few true pairs near the threshold are rejected.
void RansacOutlierRejector::refineInliers(bool essential) {
  for (int round = 0; round < kRefinementRounds; ++round) {
    const long count = std::count(inlier_.begin(), inlier_.end(), 1);
    if (count < kMinRansacPoints) return;
    const Mat3 E = fitEpipolar(inlier_, essential);
    if (!E.allFinite()) return;
    if (classifyPairs(E, refined_) < count) return;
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

  const bool essential = options_.ransac_model == OutlierRejectionModel::kEssential;
  if (essential) {
    if (!sampleConsensus()) return;  // degenerate: keep the tracks, the filter's gating decides
  } else {
    // The fundamental model (not the default) stays with OpenCV's USAC. The
    // mask is a kept vector: OpenCV resizes it in place.
    ransac_mask_.clear();
    cv::Mat model;
    try {
      model = cv::findFundamentalMat(xy_prev, xy_next, cv::USAC_DEFAULT, threshold_normalized_,
                                     options_.ransac_confidence, kMaxRansacIterations, ransac_mask_);
    } catch (const cv::Exception&) {
      return;  // degenerate configuration: keep the tracks
    }
    if (model.empty() || ransac_mask_.size() != index.size()) return;
    inlier_.resize(index.size());
    for (std::size_t k = 0; k < index.size(); ++k) inlier_[k] = ransac_mask_[k] ? 1 : 0;
  }
  result.model_fitted = true;
  refineInliers(essential);
  for (std::size_t k = 0; k < index.size(); ++k)
    if (!inlier_[k]) result.status[index[k]] = RansacStatus::kOutlier;
}

}  // namespace skidvio
