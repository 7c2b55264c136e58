#include "core/pinhole_radtan_camera.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace skidvio {
namespace {

/// Smallest positive root s of a s^2 + b s + 1 = 0, or +infinity.
double smallestPositiveRoot(double a, double b) {
  const double inf = std::numeric_limits<double>::infinity();
  if (a == 0.0) return b < 0.0 ? -1.0 / b : inf;
  const double disc = b * b - 4.0 * a;
  if (disc < 0.0) return inf;
  // Numerically stable pair: q = -(b + sign(b) sqrt(disc)) / 2, roots q / a and 1 / q.
  const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
  double best = inf;
  if (q != 0.0) {
    const double s1 = q / a;
    const double s2 = 1.0 / q;
    if (s1 > 0.0) best = std::min(best, s1);
    if (s2 > 0.0) best = std::min(best, s2);
  }
  return best;
}

/// Newton stops once distort(xy) is this close to the pixel (px).
constexpr double kNewtonStopPx = 1e-11;

}  // namespace

PinholeRadtanCamera::PinholeRadtanCamera(const CameraIntrinsics& intrinsics) : CameraModel(intrinsics) {
  if (intrinsics.distortion != DistortionModel::kRadtan) {
    throw std::invalid_argument("PinholeRadtanCamera needs the radtan distortion model");
  }
  setMaxNormalizedRadius(maxValidRadius(k_[0], k_[1]));
}

double PinholeRadtanCamera::maxValidRadius(double k1, double k2) {
  // In s = r^2: radial factor 1 + k1 s + k2 s^2, radial derivative 1 + 3 k1 s + 5 k2 s^2.
  const double s_max = std::min(smallestPositiveRoot(k2, k1), smallestPositiveRoot(5.0 * k2, 3.0 * k1));
  return std::sqrt(s_max);
}

Vec2 PinholeRadtanCamera::distortNormalized(const Vec2& xy, Mat2* d_xd_d_xy) const {
  const double k1 = k_[0], k2 = k_[1], p1 = k_[2], p2 = k_[3];
  const double x = xy.x(), y = xy.y();
  const double x2 = x * x, y2 = y * y, xy_ = x * y;
  const double r2 = x2 + y2;
  const double radial = 1.0 + r2 * (k1 + k2 * r2);
  const Vec2 xd(x * radial + 2.0 * p1 * xy_ + p2 * (r2 + 2.0 * x2),
                y * radial + p1 * (r2 + 2.0 * y2) + 2.0 * p2 * xy_);
  if (d_xd_d_xy) {
    // d(radial)/dx = 2 x (k1 + 2 k2 r^2), likewise for y.
    const double d_radial = 2.0 * (k1 + 2.0 * k2 * r2);
    const double cross = xy_ * d_radial + 2.0 * p1 * x + 2.0 * p2 * y;
    Mat2& J = *d_xd_d_xy;
    J(0, 0) = radial + x2 * d_radial + 2.0 * p1 * y + 6.0 * p2 * x;
    J(0, 1) = cross;
    J(1, 0) = cross;
    J(1, 1) = radial + y2 * d_radial + 6.0 * p1 * y + 2.0 * p2 * x;
  }
  return xd;
}

Vec2 PinholeRadtanCamera::distort(const Vec2& xy, Mat2* d_uv_d_xy) const {
  const Vec2 xd = distortNormalized(xy, d_uv_d_xy);
  if (d_uv_d_xy) {
    d_uv_d_xy->row(0) *= fx_;
    d_uv_d_xy->row(1) *= fy_;
  }
  return pixelFromDistorted(xd);
}

std::optional<Vec2> PinholeRadtanCamera::undistort(const Vec2& uv) const {
  const Vec2 target = distortedFromPixel(uv);
  if (!target.allFinite()) return std::nullopt;

  // Newton on distortNormalized(xy) = target from xy = target, with step
  // halving whenever a full step does not reduce the pixel residual.
  Vec2 xy = target;
  Mat2 J;
  Vec2 res = distortNormalized(xy, &J) - target;
  double err = residualPx(res);
  for (int it = 0; it < kUndistortMaxIterations && err > kNewtonStopPx; ++it) {
    const double det = J.determinant();
    if (!(std::abs(det) > 1e-14)) break;
    const Vec2 step = J.inverse() * res;
    bool improved = false;
    double alpha = 1.0;
    for (int halving = 0; halving < 30 && !improved; ++halving, alpha *= 0.5) {
      const Vec2 candidate = xy - alpha * step;
      Mat2 J_candidate;
      const Vec2 res_candidate = distortNormalized(candidate, &J_candidate) - target;
      const double err_candidate = residualPx(res_candidate);
      if (err_candidate < err) {
        xy = candidate;
        J = J_candidate;
        res = res_candidate;
        err = err_candidate;
        improved = true;
      }
    }
    if (!improved) break;
  }

  // Accept only a true inverse inside the one-to-one region.
  if (!(err <= kUndistortTolerancePx)) return std::nullopt;
  if (!(xy.squaredNorm() <= maxNormalizedRadius() * maxNormalizedRadius())) return std::nullopt;
  if (!(J.determinant() > 0.0)) return std::nullopt;
  return xy;
}

}  // namespace skidvio
