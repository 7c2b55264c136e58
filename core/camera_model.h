#pragma once
/// Camera projection models (DESIGN.md section 2; docs/camera_models.md).
///
/// Conventions, shared by every model:
/// - Camera frame C: x right, y down, z forward along the optical axis.
/// - Normalized coordinates xy = [x/z, y/z] of a point p_C = [x, y, z].
/// - Pixels uv = [u, v] as OpenCV and Kalibr write them: the centre of the
///   top-left pixel is (0, 0), u grows to the right, v downwards; the image
///   covers [-0.5, width - 0.5] x [-0.5, height - 0.5].
/// - uv = [fx * xd + cx, fy * yd + cy], with xd = distortion(xy) (no skew).
///
/// project/distort allocate nothing (they run thousands of times per
/// keyframe); construction is where the validity limits are computed.
#include <cmath>
#include <memory>
#include <optional>
#include <string>

#include "core/camera_intrinsics.h"
#include "core/types.h"

namespace skidvio {

/// Points with z below this (metres, in C) do not project: behind the camera,
/// or so close to the image plane that xy = [x/z, y/z] is meaningless.
constexpr double kMinProjectionDepth = 1e-6;

/// undistort succeeds only when distort(result) lands within this many pixels
/// of the input pixel; otherwise it returns nullopt.
constexpr double kUndistortTolerancePx = 1e-8;

/// Iteration limit of the undistortion solvers.
constexpr int kUndistortMaxIterations = 40;

/// A calibrated monocular camera: pinhole projection plus a lens distortion.
class CameraModel {
 public:
  virtual ~CameraModel() = default;

  int width() const { return intrinsics_.width; }    ///< px
  int height() const { return intrinsics_.height; }  ///< px
  const CameraIntrinsics& intrinsics() const { return intrinsics_; }

  /// Largest normalized radius |xy| for which the distortion is one-to-one
  /// (its radial derivative stays positive); +infinity when it always is.
  /// Beyond it a lens polynomial folds back, and a point far outside the field
  /// of view would land inside the image; project refuses such points.
  double maxNormalizedRadius() const { return max_normalized_radius_; }

  /// Pixel of a point p_C (metres, in C), with optionally d_uv/d_p_C (2x3,
  /// px/m) = d_uv_d_xy * d_xy_d_pC. nullopt when z < kMinProjectionDepth,
  /// when |xy| > maxNormalizedRadius(), or when the result is not finite.
  /// Does not check the image bounds (see inImage).
  std::optional<Vec2> project(const Vec3& p_C, Mat23* d_uv_d_pC = nullptr) const;

  /// Pixel of normalized coordinates xy, with optionally d_uv/d_xy (2x2, px).
  /// Evaluates the lens formula as is, without the validity checks of project.
  virtual Vec2 distort(const Vec2& xy, Mat2* d_uv_d_xy = nullptr) const = 0;

  /// Normalized coordinates xy of the pixel uv: the inverse of distort within
  /// |xy| <= maxNormalizedRadius(), found by a safeguarded Newton iteration.
  /// nullopt when the iteration does not converge, when the solution lies in
  /// the folded region, or when distort(xy) misses uv by more than
  /// kUndistortTolerancePx: never a wrong point.
  virtual std::optional<Vec2> undistort(const Vec2& uv) const = 0;

  /// Unit bearing vector in C of the ray through pixel uv ([x, y, 1]
  /// normalized, with [x, y] = undistort(uv)); nullopt when undistort fails.
  std::optional<Vec3> unprojectBearing(const Vec2& uv) const;

  /// True when uv is at least border_px away from the outermost pixel centres:
  /// border_px <= u <= width - 1 - border_px, likewise for v.
  bool inImage(const Vec2& uv, double border_px = 0.0) const;

 protected:
  /// Validates the intrinsics (validateCameraIntrinsics) and keeps a copy.
  explicit CameraModel(const CameraIntrinsics& intrinsics);

  /// Pixel from distorted normalized coordinates: K * [xd, yd, 1].
  Vec2 pixelFromDistorted(const Vec2& xy_distorted) const {
    return Vec2(fx_ * xy_distorted.x() + cx_, fy_ * xy_distorted.y() + cy_);
  }
  /// Distorted normalized coordinates from a pixel: K^-1 * [u, v, 1].
  Vec2 distortedFromPixel(const Vec2& uv) const { return Vec2((uv.x() - cx_) / fx_, (uv.y() - cy_) / fy_); }

  /// Pixel distance of a residual given in distorted normalized coordinates.
  double residualPx(const Vec2& residual_distorted) const {
    return std::hypot(fx_ * residual_distorted.x(), fy_ * residual_distorted.y());
  }

  /// Set once by the derived constructor.
  void setMaxNormalizedRadius(double r) { max_normalized_radius_ = r; }

  double fx_, fy_, cx_, cy_;  ///< px
  double k_[4];               ///< the 4 distortion coefficients, in Kalibr order

 private:
  CameraIntrinsics intrinsics_;
  double max_normalized_radius_;
};

/// Empty when the intrinsics are usable; otherwise one sentence naming the
/// first bad field (fx, fy > 0; 0 <= cx < width, 0 <= cy < height; width,
/// height > 0; exactly 4 distortion coefficients; all finite; a known model).
std::string cameraIntrinsicsProblem(const CameraIntrinsics& intrinsics);

/// Throws std::invalid_argument with cameraIntrinsicsProblem's sentence.
/// The config loader catches it and adds file and line (InputError).
void validateCameraIntrinsics(const CameraIntrinsics& intrinsics);

/// The camera model that intrinsics.distortion names; throws
/// std::invalid_argument (validateCameraIntrinsics) on bad intrinsics.
std::unique_ptr<CameraModel> makeCamera(const CameraIntrinsics& intrinsics);

}  // namespace skidvio
