#pragma once
/// Pinhole camera with radial-tangential distortion: OpenCV's plumb_bob with
/// [k1, k2, p1, p2] (k3 = 0), Kalibr's `pinhole` + `radtan`. See
/// docs/camera_models.md.
#include <optional>

#include "core/camera_model.h"

namespace skidvio {

/// For normalized xy = [x, y], r^2 = x^2 + y^2:
///   xd = x (1 + k1 r^2 + k2 r^4) + 2 p1 x y + p2 (r^2 + 2 x^2)
///   yd = y (1 + k1 r^2 + k2 r^4) + p1 (r^2 + 2 y^2) + 2 p2 x y
///   uv = [fx xd + cx, fy yd + cy]
/// (cv::projectPoints with distCoeffs = [k1, k2, p1, p2]).
class PinholeRadtanCamera final : public CameraModel {
 public:
  /// Throws std::invalid_argument on bad intrinsics or a non-radtan model.
  explicit PinholeRadtanCamera(const CameraIntrinsics& intrinsics);

  Vec2 distort(const Vec2& xy, Mat2* d_uv_d_xy = nullptr) const override;
  std::optional<Vec2> undistort(const Vec2& uv) const override;

  /// Radial validity limit: the smallest r > 0 where either the radial factor
  /// 1 + k1 r^2 + k2 r^4 or the radial derivative d(r (1 + k1 r^2 + k2 r^4))/dr
  /// = 1 + 3 k1 r^2 + 5 k2 r^4 reaches zero; +infinity if neither does. The
  /// tangential terms are left out of this limit (they are small for real
  /// lenses); undistort checks the full Jacobian.
  static double maxValidRadius(double k1, double k2);

 private:
  /// xd = distortion(xy) in normalized coordinates, optionally d_xd_d_xy.
  Vec2 distortNormalized(const Vec2& xy, Mat2* d_xd_d_xy) const;
};

}  // namespace skidvio
