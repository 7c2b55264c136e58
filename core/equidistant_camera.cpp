#include "core/equidistant_camera.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace skidvio {
namespace {

constexpr double kHalfPi = 1.57079632679489661923;

/// Below this normalized radius the distortion is the identity to double
/// precision: theta_d / r = 1 + (k1 - 1/3) r^2 + O(r^4).
constexpr double kSmallRadius = 1e-10;

/// Newton stops once theta_d(theta) is this close to the pixel's (px).
constexpr double kNewtonStopPx = 1e-11;

/// Grid on which the first zero of d theta_d / d theta is bracketed.
constexpr int kThetaGridSteps = 2000;

}  // namespace

EquidistantCamera::EquidistantCamera(const CameraIntrinsics& intrinsics) : CameraModel(intrinsics) {
  if (intrinsics.distortion != DistortionModel::kEquidistant) {
    throw std::invalid_argument("EquidistantCamera needs the equidistant distortion model");
  }
  // First theta in (0, pi/2) where theta_d stops increasing: bracket on a grid,
  // then bisect. A sign change narrower than the grid step would be missed.
  theta_max_ = kHalfPi;
  double prev = 0.0;
  for (int i = 1; i <= kThetaGridSteps; ++i) {
    const double theta = kHalfPi * i / kThetaGridSteps;
    double slope = 0.0;
    distortTheta(theta, &slope);
    if (!(slope > 0.0)) {
      double lo = prev, hi = theta;
      for (int b = 0; b < 60; ++b) {
        const double mid = 0.5 * (lo + hi);
        distortTheta(mid, &slope);
        (slope > 0.0 ? lo : hi) = mid;
      }
      theta_max_ = lo;
      break;
    }
    prev = theta;
  }
  theta_d_max_ = distortTheta(theta_max_, nullptr);
  setMaxNormalizedRadius(theta_max_ < kHalfPi ? std::tan(theta_max_) : std::numeric_limits<double>::infinity());
}

double EquidistantCamera::distortTheta(double theta, double* d_theta_d_d_theta) const {
  const double k1 = k_[0], k2 = k_[1], k3 = k_[2], k4 = k_[3];
  const double t2 = theta * theta;
  if (d_theta_d_d_theta) {
    *d_theta_d_d_theta = 1.0 + t2 * (3.0 * k1 + t2 * (5.0 * k2 + t2 * (7.0 * k3 + t2 * 9.0 * k4)));
  }
  return theta * (1.0 + t2 * (k1 + t2 * (k2 + t2 * (k3 + t2 * k4))));
}

Vec2 EquidistantCamera::distortNormalized(const Vec2& xy, Mat2* d_xd_d_xy) const {
  const double r = std::hypot(xy.x(), xy.y());
  if (r < kSmallRadius) {
    // Optical axis: the limit of theta_d / r is 1, the Jacobian the identity
    // (the correction is O(r^2) < 1e-20).
    if (d_xd_d_xy) d_xd_d_xy->setIdentity();
    return xy;
  }
  const double theta = std::atan(r);
  double d_theta_d_d_theta = 0.0;
  const double theta_d = distortTheta(theta, d_xd_d_xy ? &d_theta_d_d_theta : nullptr);
  const double scale = theta_d / r;
  if (d_xd_d_xy) {
    // xd = s(r) xy with u = xy / r:
    //   d xd / d xy = s I + (d theta_d/d r - s) u u^T,  d theta_d/d r = theta_d'(theta) / (1 + r^2).
    const Vec2 u = xy / r;
    const double radial_slope = d_theta_d_d_theta / (1.0 + r * r);
    *d_xd_d_xy = scale * Mat2::Identity() + (radial_slope - scale) * u * u.transpose();
  }
  return scale * xy;
}

Vec2 EquidistantCamera::distort(const Vec2& xy, Mat2* d_uv_d_xy) const {
  const Vec2 xd = distortNormalized(xy, d_uv_d_xy);
  if (d_uv_d_xy) {
    d_uv_d_xy->row(0) *= fx_;
    d_uv_d_xy->row(1) *= fy_;
  }
  return pixelFromDistorted(xd);
}

std::optional<Vec2> EquidistantCamera::undistort(const Vec2& uv) const {
  const Vec2 xd = distortedFromPixel(uv);
  if (!xd.allFinite()) return std::nullopt;
  const double theta_d = xd.norm();
  // Beyond theta_d(theta_max) the lens folds back (or theta reaches 90 deg):
  // no normalized point maps here.
  if (!(theta_d < theta_d_max_)) return std::nullopt;

  Vec2 xy = xd;
  if (theta_d >= kSmallRadius) {
    // Safeguarded Newton for theta_d(theta) = theta_d on the bracket
    // [0, theta_max], where theta_d(.) is increasing.
    const double px_per_rad = std::max(fx_, fy_);
    double lo = 0.0, hi = theta_max_;
    double theta = theta_d < hi ? theta_d : 0.5 * hi;
    for (int it = 0; it < kUndistortMaxIterations; ++it) {
      double slope = 0.0;
      const double f = distortTheta(theta, &slope) - theta_d;
      if (std::abs(f) * px_per_rad <= kNewtonStopPx) break;
      (f < 0.0 ? lo : hi) = theta;
      double next = theta - f / slope;
      if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
      theta = next;
    }
    if (!(theta < kHalfPi)) return std::nullopt;
    xy = xd * (std::tan(theta) / theta_d);
  }

  // Accept only a true inverse inside the one-to-one region.
  if (!xy.allFinite()) return std::nullopt;
  if (!(xy.squaredNorm() <= maxNormalizedRadius() * maxNormalizedRadius())) return std::nullopt;
  if (!(residualPx(distortNormalized(xy, nullptr) - xd) <= kUndistortTolerancePx)) return std::nullopt;
  return xy;
}

}  // namespace skidvio
