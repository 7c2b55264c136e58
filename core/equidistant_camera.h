#pragma once
/// Pinhole camera with equidistant (fisheye) distortion: OpenCV's
/// cv::fisheye model, Kalibr's `pinhole` + `equidistant`, coefficients
/// [k1, k2, k3, k4]. See docs/camera_models.md.
#include <optional>

#include "core/camera_model.h"

namespace skidvio {

/// For normalized xy, r = |xy|, theta = atan(r) (angle from the optical axis):
///   theta_d = theta (1 + k1 theta^2 + k2 theta^4 + k3 theta^6 + k4 theta^8)
///   xd = (theta_d / r) xy   (-> xy as r -> 0)
///   uv = [fx xd + cx, fy yd + cy]
/// (cv::fisheye::projectPoints with alpha = 0). Normalized coordinates only
/// cover theta < 90 deg, so this model sees less than a 180 deg field of view.
class EquidistantCamera final : public CameraModel {
 public:
  /// Throws std::invalid_argument on bad intrinsics or a non-equidistant model.
  explicit EquidistantCamera(const CameraIntrinsics& intrinsics);

  Vec2 distort(const Vec2& xy, Mat2* d_uv_d_xy = nullptr) const override;
  std::optional<Vec2> undistort(const Vec2& uv) const override;

  /// Largest angle from the optical axis (rad) where d theta_d / d theta > 0,
  /// at most pi/2; maxNormalizedRadius() = tan(maxTheta()).
  double maxTheta() const { return theta_max_; }

 private:
  /// xd = distortion(xy) in normalized coordinates, optionally d_xd_d_xy.
  Vec2 distortNormalized(const Vec2& xy, Mat2* d_xd_d_xy) const;
  /// theta_d(theta), optionally d theta_d / d theta.
  double distortTheta(double theta, double* d_theta_d_d_theta) const;

  double theta_max_;    ///< rad
  double theta_d_max_;  ///< theta_d(theta_max_), rad
};

}  // namespace skidvio
