#pragma once
/// Rejection of tracks inconsistent with one rigid camera motion: RANSAC on
/// the essential (or fundamental) matrix of point pairs undistorted with our
/// camera model (docs/frontend.md "Outlier rejection").
///
/// The RANSAC is our own and allocates nothing once its vectors have grown
/// (issue 21): minimal samples of 5 pairs (fivePointEssential) drawn by a
/// seeded std::mt19937 (reseeded every call, so a classification is
/// reproducible), scored by the Sampson distance, with adaptive termination
/// at ransac_confidence; then LO-RANSAC's least-squares refit on the
/// inliers. The fundamental model (not the default) is OpenCV's USAC.
///
/// The pixels are undistorted with CameraModel::undistort (not
/// cv::undistortPoints, which is unreliable at strong distortion) into
/// normalized coordinates xy = [x/z, y/z] of C; the model is fitted there,
/// with the pixel threshold divided by the mean focal length.
#include <opencv2/core.hpp>

#include <array>
#include <memory>
#include <random>
#include <vector>

#include "core/camera_model.h"
#include "frontend/frontend_options.h"

namespace skidvio {

/// Fewest point pairs RANSAC is run on; with fewer, every pair that
/// undistorts is kept (model_fitted false).
constexpr int kMinRansacPoints = 10;

/// Fate of one point pair.
enum class RansacStatus : unsigned char {
  kInlier,
  kOutlier,            ///< epipolar error above ransac_threshold_px for the best model
  kUndistortFailed,    ///< a pixel has no normalized coordinates in the camera model
};

struct RansacResult {
  std::vector<RansacStatus> status;  ///< one per pair
  bool model_fitted = false;         ///< false: too few pairs, model kNone, or the fit failed
};

class RansacOutlierRejector {
 public:
  /// Uses ransac_model, ransac_threshold_px and ransac_confidence. Throws
  /// std::invalid_argument when the options are unusable or camera is null.
  RansacOutlierRejector(const FrontendOptions& options, std::shared_ptr<const CameraModel> camera);

  /// Classifies the pairs (prev_uv[i], next_uv[i]) (distorted px, the same
  /// camera at two times). When the fit fails (degenerate data), every pair
  /// that undistorts is kept. Deterministic: the sampler is reseeded with a
  /// fixed seed on every call.
  RansacResult classify(const std::vector<cv::Point2f>& prev_uv, const std::vector<cv::Point2f>& next_uv);
  /// The same into `result`, whose storage is reused. Keeps its work storage
  /// between calls (not thread-safe).
  void classify(const std::vector<cv::Point2f>& prev_uv, const std::vector<cv::Point2f>& next_uv,
                RansacResult& result);

  /// The RANSAC threshold in normalized units: ransac_threshold_px / ((fx + fy) / 2).
  double thresholdNormalized() const { return threshold_normalized_; }

 private:
  /// Least-squares (normalized 8-point) epipolar matrix of the pairs marked
  /// in `use`, with the essential constraint (two equal singular values, one
  /// zero) or the fundamental one (rank 2).
  Mat3 fitEpipolar(const std::vector<unsigned char>& use, bool essential) const;
  /// RANSAC of the essential matrix over minimal samples; leaves its best
  /// classification in `inlier_`. False when no sample gave a model that
  /// its 5 pairs fit.
  bool sampleConsensus();
  /// Marks in `mask` the pairs within the threshold of E; returns their count.
  int classifyPairs(const Mat3& E, std::vector<unsigned char>& mask, double* cost = nullptr) const;
  /// LO-RANSAC's refit and re-classification of `inlier_` (see the .cpp).
  void refineInliers(bool essential);

  FrontendOptions options_;
  std::shared_ptr<const CameraModel> camera_;
  double threshold_normalized_;
  std::mt19937 rng_;

  // Work storage kept between calls: normalized coordinates of the pairs that
  // undistort, their indices, USAC's mask, RANSAC's best and current
  // classification and the refinement's.
  std::vector<cv::Point2d> xy_prev_, xy_next_;
  std::vector<std::size_t> index_;
  std::vector<unsigned char> ransac_mask_, inlier_, candidate_, refined_;
};

}  // namespace skidvio
