#pragma once
/// The visual frontend: FAST corners on a grid tracked by pyramidal KLT from
/// one processed (key)frame to the next (paper Sec. vi-constraint;
/// docs/frontend.md). Its output is the FeatureFrame that cam0/tracks.csv
/// gives, so the filter cannot tell images from pre-tracked input.
///
/// Per frame: KLT of the previous frame's features (KltTracker: flow,
/// border/mask, forward-backward; started at the rotation-predicted
/// positions when the caller gives the camera rotation), RANSAC on the undistorted pairs
/// (RansacOutlierRejector), then detection (GridDetector) tops the frame up
/// to num_features. A feature keeps its id while it is tracked; new features
/// get fresh ids, increasing from 0 and never reused.
#include <opencv2/core.hpp>

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "core/camera_model.h"
#include "core/sensor_data.h"
#include "core/types.h"
#include "frontend/frontend_options.h"
#include "frontend/grid_detector.h"
#include "frontend/klt_tracker.h"
#include "frontend/ransac_outlier_rejector.h"

namespace skidvio {

/// What happened to the features of one frame. Each previous feature is
/// counted once: tracked + lost_flow + lost_border + lost_fb +
/// lost_undistort + lost_ransac = the previous frame's total.
struct TrackingStats {
  int tracked = 0;         ///< features continued from the previous frame
  int lost_flow = 0;       ///< KLT did not converge
  int lost_border = 0;     ///< left the image (border_px) or entered the mask
  int lost_fb = 0;         ///< forward-backward error above fb_threshold_px
  int lost_undistort = 0;  ///< a pixel outside the camera model's valid region
  int lost_ransac = 0;     ///< inconsistent with the RANSAC motion model
  int new_features = 0;    ///< detected in this frame
  int total = 0;           ///< tracked + new_features: the size of the output frame
  bool ransac_fitted = false;  ///< false when RANSAC was skipped (few tracks, model none) or failed
};

class FeatureTracker {
 public:
  /// `camera` gives the image size and the undistortion for RANSAC. `mask`
  /// is empty or CV_8UC1 of the camera's size, non-zero where features may
  /// lie (loadMask); features also keep border_px away from its zero region.
  /// Throws std::invalid_argument on unusable options, a null camera or a
  /// wrong mask.
  FeatureTracker(const FrontendOptions& options, std::shared_ptr<const CameraModel> camera,
                 const cv::Mat& mask = cv::Mat());

  /// Tracks the features of the previous call into `grey` (CV_8UC1 of the
  /// camera's size, already equalized, e.g. by ImageLoader) and tops up with
  /// new ones. Returns the features of this frame at t_ns: first the tracked
  /// ones (in the previous frame's order), then the new ones; uv are
  /// distorted pixels. Fills `stats` when given. Throws std::invalid_argument
  /// on a wrong image or a t_ns not after the previous frame's.
  ///
  /// `R_Ccur_Cprev`, when given and klt_predict_rotation is on, is the camera
  /// rotation from the previous frame to this one (rotates previous-frame
  /// vectors into this frame, e.g. from the gyro: cameraRotationFromImu):
  /// KLT starts at each feature's rotated position (predictRotatedPixels).
  FeatureFrame track(TimeNs t_ns, const cv::Mat& grey, TrackingStats* stats = nullptr,
                     const std::optional<Mat3>& R_Ccur_Cprev = std::nullopt);
  /// The same into `frame`, whose storage is reused: after the first frames
  /// a call allocates only inside OpenCV (docs/library.md "Memory").
  void track(TimeNs t_ns, const cv::Mat& grey, FeatureFrame& frame, TrackingStats* stats = nullptr,
             const std::optional<Mat3>& R_Ccur_Cprev = std::nullopt);

  /// As track, with the caller's prediction of where each feature of the
  /// previous output frame lies in this image (px, in that frame's order;
  /// ignored unless it has one point per previous feature).
  FeatureFrame trackPredicted(TimeNs t_ns, const cv::Mat& grey, const std::vector<cv::Point2f>& predicted_uv,
                              TrackingStats* stats = nullptr);

  /// Forgets every track: the next frame only detects (its ids stay fresh).
  void reset();

  const FrontendOptions& options() const { return options_; }
  /// Zero where no feature may lie: the mask's zero region grown by
  /// border_px (empty when there is no mask).
  const cv::Mat& usableRegion() const { return usable_; }

 private:
  void trackImpl(TimeNs t_ns, const cv::Mat& grey, const std::vector<cv::Point2f>* predicted_uv,
                 TrackingStats* stats, FeatureFrame& frame);

  FrontendOptions options_;
  std::shared_ptr<const CameraModel> camera_;
  cv::Mat usable_;
  GridDetector detector_;
  KltTracker klt_;
  RansacOutlierRejector rejector_;

  bool has_previous_ = false;
  TimeNs previous_t_ns_ = 0;
  ImagePyramid previous_pyramid_, pyramid_;
  std::vector<cv::Point2f> previous_uv_;
  std::vector<std::int64_t> previous_ids_;
  std::int64_t next_id_ = 0;

  // Per-frame work storage, kept so that a frame reuses it (swapped with
  // previous_uv_ and previous_ids_ at the end of each frame).
  std::vector<cv::Point2f> predicted_uv_, next_uv_, kept_prev_, kept_uv_, fresh_;
  std::vector<std::int64_t> kept_ids_;
  std::vector<KltStatus> klt_status_;
  RansacResult ransac_;
};

}  // namespace skidvio
