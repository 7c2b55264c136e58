#include "frontend/feature_tracker.h"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <stdexcept>
#include <utility>

#include "frontend/rotation_prediction.h"

namespace skidvio {

namespace {

const CameraModel& requireCamera(const std::shared_ptr<const CameraModel>& camera) {
  if (!camera) throw std::invalid_argument("FeatureTracker: camera model is null");
  return *camera;
}

/// The mask's zero region grown by border_px (a feature's KLT window should
/// not reach onto the robot's body, which moves with the camera).
cv::Mat usableRegionOf(const cv::Mat& mask, const CameraModel& camera, double border_px) {
  if (mask.empty()) return cv::Mat();
  if (mask.type() != CV_8UC1 || mask.cols != camera.width() || mask.rows != camera.height())
    throw std::invalid_argument("FeatureTracker: mask must be CV_8UC1 of the camera's resolution");
  cv::Mat usable;
  cv::compare(mask, 0, usable, cv::CMP_GT);
  const int r = static_cast<int>(std::ceil(border_px));
  if (r > 0) {
    const cv::Mat disk = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * r + 1, 2 * r + 1));
    cv::erode(usable, usable, disk);  // the image edge is not eroded (default border value)
  }
  return usable;
}

}  // namespace

FeatureTracker::FeatureTracker(const FrontendOptions& options, std::shared_ptr<const CameraModel> camera,
                               const cv::Mat& mask)
    : options_(options),
      camera_(std::move(camera)),
      usable_(usableRegionOf(mask, requireCamera(camera_), options.border_px)),
      detector_(options, camera_->width(), camera_->height()),
      klt_(options),
      rejector_(options, camera_) {
  // A frame holds at most num_features features: reserved once, no vector grows later.
  const std::size_t n = static_cast<std::size_t>(options_.num_features);
  for (auto* v : {&previous_uv_, &predicted_uv_, &next_uv_, &kept_prev_, &kept_uv_, &fresh_}) v->reserve(n);
  previous_ids_.reserve(n);
  kept_ids_.reserve(n);
  klt_status_.reserve(n);
  ransac_.status.reserve(n);
}

void FeatureTracker::reset() {
  has_previous_ = false;
  previous_uv_.clear();
  previous_ids_.clear();
  previous_pyramid_.clear();
}

FeatureFrame FeatureTracker::track(TimeNs t_ns, const cv::Mat& grey, TrackingStats* stats,
                                   const std::optional<Mat3>& R_Ccur_Cprev) {
  FeatureFrame frame;
  track(t_ns, grey, frame, stats, R_Ccur_Cprev);
  return frame;
}

void FeatureTracker::track(TimeNs t_ns, const cv::Mat& grey, FeatureFrame& frame, TrackingStats* stats,
                           const std::optional<Mat3>& R_Ccur_Cprev) {
  if (R_Ccur_Cprev && options_.klt_predict_rotation && has_previous_ && !previous_uv_.empty()) {
    predictRotatedPixels(*camera_, *R_Ccur_Cprev, previous_uv_, predicted_uv_);
    trackImpl(t_ns, grey, &predicted_uv_, stats, frame);
    return;
  }
  trackImpl(t_ns, grey, nullptr, stats, frame);
}

FeatureFrame FeatureTracker::trackPredicted(TimeNs t_ns, const cv::Mat& grey,
                                            const std::vector<cv::Point2f>& predicted_uv, TrackingStats* stats) {
  FeatureFrame frame;
  trackImpl(t_ns, grey, predicted_uv.size() == previous_uv_.size() ? &predicted_uv : nullptr, stats, frame);
  return frame;
}

void FeatureTracker::trackImpl(TimeNs t_ns, const cv::Mat& grey, const std::vector<cv::Point2f>* predicted_uv,
                               TrackingStats* stats, FeatureFrame& frame) {
  if (grey.type() != CV_8UC1 || grey.cols != camera_->width() || grey.rows != camera_->height()) {
    throw std::invalid_argument("FeatureTracker::track: image must be CV_8UC1 of " + std::to_string(camera_->width()) +
                                " x " + std::to_string(camera_->height()) + " px (the camera's resolution)");
  }
  if (has_previous_ && t_ns <= previous_t_ns_)
    throw std::invalid_argument("FeatureTracker::track: timestamps must increase");

  TrackingStats s;
  klt_.buildPyramid(grey, pyramid_);

  // 1. KLT from the previous frame, with its own checks.
  std::vector<cv::Point2f>& kept_prev = kept_prev_;
  std::vector<cv::Point2f>& kept_uv = kept_uv_;
  std::vector<std::int64_t>& kept_ids = kept_ids_;
  kept_prev.clear();
  kept_uv.clear();
  kept_ids.clear();
  if (has_previous_ && !previous_uv_.empty()) {
    std::vector<cv::Point2f>& next_uv = next_uv_;
    std::vector<KltStatus>& klt_status = klt_status_;
    klt_.track(previous_pyramid_, pyramid_, previous_uv_, next_uv, klt_status, usable_, predicted_uv);
    for (std::size_t i = 0; i < previous_uv_.size(); ++i) {
      switch (klt_status[i]) {
        case KltStatus::kTracked:
          kept_prev.push_back(previous_uv_[i]);
          kept_uv.push_back(next_uv[i]);
          kept_ids.push_back(previous_ids_[i]);
          break;
        case KltStatus::kLostFlow: ++s.lost_flow; break;
        case KltStatus::kLostBorder: ++s.lost_border; break;
        case KltStatus::kLostForwardBackward: ++s.lost_fb; break;
      }
    }

    // 2. RANSAC on the undistorted pairs.
    const RansacResult& ransac = ransac_;
    rejector_.classify(kept_prev, kept_uv, ransac_);
    s.ransac_fitted = ransac.model_fitted;
    std::size_t n = 0;
    for (std::size_t k = 0; k < kept_uv.size(); ++k) {
      if (ransac.status[k] == RansacStatus::kOutlier) {
        ++s.lost_ransac;
      } else if (ransac.status[k] == RansacStatus::kUndistortFailed) {
        ++s.lost_undistort;
      } else {
        kept_uv[n] = kept_uv[k];
        kept_ids[n] = kept_ids[k];
        ++n;
      }
    }
    kept_uv.resize(n);
    kept_ids.resize(n);
  }
  s.tracked = static_cast<int>(kept_uv.size());

  // 3. Top up with new corners away from the tracks.
  std::vector<cv::Point2f>& fresh = fresh_;
  detector_.detect(grey, kept_uv, usable_, fresh);
  s.new_features = static_cast<int>(fresh.size());
  for (const cv::Point2f& p : fresh) {
    kept_uv.push_back(p);
    kept_ids.push_back(next_id_++);
  }
  s.total = static_cast<int>(kept_uv.size());

  frame.t_ns = t_ns;
  frame.features.resize(kept_uv.size());
  for (std::size_t i = 0; i < kept_uv.size(); ++i) {
    frame.features[i].feature_id = kept_ids[i];
    frame.features[i].uv = Vec2(kept_uv[i].x, kept_uv[i].y);
  }

  // Swapped, not moved: both vectors keep their storage for the next frame.
  previous_uv_.swap(kept_uv);
  previous_ids_.swap(kept_ids);
  std::swap(previous_pyramid_, pyramid_);
  previous_t_ns_ = t_ns;
  has_previous_ = true;
  if (stats) *stats = s;
}

}  // namespace skidvio
