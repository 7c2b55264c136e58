#pragma once
/// Synthetic textured images with known motion, for frontend tests and
/// benchmarks. Deterministic for a given seed.
///
/// A view of a texture is the image whose pixel u shows the texture at
/// M * [u; 1] (M: 2x3, frame px -> texture px); a feature at u1 in view 1
/// is at u2 = M2^-1 * M1 * u1 in view 2. A rotation about the principal
/// point and a shift of the image are what a pinhole camera sees of a
/// fronto-parallel plane when it rolls about its axis and translates
/// parallel to the plane: one rigid motion, so RANSAC keeps every track.
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "core/camera_intrinsics.h"
#include "core/camera_model.h"

namespace skidvio::test {

/// A grey texture defined analytically: random rotated rectangles (random
/// grey levels, painted over each other on a mid-grey background) whose
/// edges are blurred by a Gaussian of edge_sigma px. A view samples it
/// exactly at any subpixel position, so shifted and rotated views have no
/// interpolation error (warpAffine's would bias the tracks by ~0.05 px).
class AnalyticTexture {
 public:
  /// Shapes are spread over [0, width] x [0, height] (texture px), with
  /// sides of 5 to 40 px; num_shapes ~ width * height / 900 gives a
  /// corner-rich texture.
  AnalyticTexture(double width, double height, unsigned seed, int num_shapes, double edge_sigma = 1.0)
      : edge_sigma_(edge_sigma) {
    erf_table_.resize(2 * kErfTableHalf + 2);
    for (std::size_t i = 0; i < erf_table_.size(); ++i)
      erf_table_[i] = std::erf((static_cast<double>(i) - kErfTableHalf) / kErfTableScale);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> ux(0.0, width), uy(0.0, height), side(5.0, 40.0), angle(0.0, M_PI);
    std::uniform_real_distribution<double> grey(0.0, 255.0);
    for (int i = 0; i < num_shapes; ++i) {
      Shape s;
      s.centre = cv::Point2d(ux(rng), uy(rng));
      s.half_w = 0.5 * side(rng);
      s.half_h = 0.5 * side(rng);
      s.angle = angle(rng);
      s.grey = grey(rng);
      shapes_.push_back(s);
    }
  }

  /// The 8-bit view (size px) whose pixel u shows the texture at M * [u; 1]
  /// (M: a similarity, frame px -> texture px), on a mid-grey background.
  cv::Mat render(const cv::Matx23d& M, const cv::Size& size) const {
    cv::Mat_<float> image(size, 128.0f);
    paint(image, M);
    cv::Mat out;
    image.convertTo(out, CV_8U);  // rounds and saturates
    return out;
  }

  /// Paints the shapes over `image` (grey levels), as render does: a layer in
  /// front of what the image already shows.
  void paint(cv::Mat_<float>& image, const cv::Matx23d& M) const {
    const cv::Size size = image.size();
    cv::Matx23d M_inv;
    cv::invertAffineTransform(M, M_inv);
    const double scale = std::sqrt(std::abs(M(0, 0) * M(1, 1) - M(0, 1) * M(1, 0)));  // texture px per view px
    const double k = 1.0 / (edge_sigma_ * std::sqrt(2.0));
    const double reach = 6.0 * edge_sigma_;
    for (const Shape& s : shapes_) {
      const double radius = (std::hypot(s.half_w, s.half_h) + reach) / scale;
      const cv::Point2d c(M_inv(0, 0) * s.centre.x + M_inv(0, 1) * s.centre.y + M_inv(0, 2),
                          M_inv(1, 0) * s.centre.x + M_inv(1, 1) * s.centre.y + M_inv(1, 2));
      const int u0 = std::max(0, static_cast<int>(std::floor(c.x - radius)));
      const int u1 = std::min(size.width - 1, static_cast<int>(std::ceil(c.x + radius)));
      const int v0 = std::max(0, static_cast<int>(std::floor(c.y - radius)));
      const int v1 = std::min(size.height - 1, static_cast<int>(std::ceil(c.y + radius)));
      const double ca = std::cos(s.angle), sa = std::sin(s.angle);
      for (int v = v0; v <= v1; ++v) {
        for (int u = u0; u <= u1; ++u) {
          const double X = M(0, 0) * u + M(0, 1) * v + M(0, 2) - s.centre.x;
          const double Y = M(1, 0) * u + M(1, 1) * v + M(1, 2) - s.centre.y;
          const double x = ca * X + sa * Y, y = -sa * X + ca * Y;  // in the shape's axes
          if (std::abs(x) > s.half_w + reach || std::abs(y) > s.half_h + reach) continue;  // alpha < 1e-8
          const double alpha = 0.25 * (fastErf((x + s.half_w) * k) - fastErf((x - s.half_w) * k)) *
                               (fastErf((y + s.half_h) * k) - fastErf((y - s.half_h) * k));
          float& p = image(v, u);
          p = static_cast<float>(p + alpha * (s.grey - p));
        }
      }
    }
  }

 private:
  /// erf by linear interpolation in a table (error below 1e-7), for speed.
  static constexpr double kErfTableScale = 1024.0;  // entries per unit
  static constexpr int kErfTableHalf = 5 * 1024;    // covers [-5, 5]; erf is +-1 beyond
  double fastErf(double z) const {
    const double t = z * kErfTableScale + kErfTableHalf;
    if (t <= 0.0) return -1.0;
    if (t >= 2.0 * kErfTableHalf) return 1.0;
    const std::size_t i = static_cast<std::size_t>(t);
    const double f = t - static_cast<double>(i);
    return erf_table_[i] + f * (erf_table_[i + 1] - erf_table_[i]);
  }

  struct Shape {
    cv::Point2d centre;
    double half_w, half_h, angle, grey;
  };
  std::vector<Shape> shapes_;
  double edge_sigma_;
  std::vector<double> erf_table_;
};

/// Frame-to-texture map of a view: the frame's pixel u shows the texture at
/// R(angle) * (u - centre) + centre + offset, with R a rotation by angle_rad
/// (positive: from +u towards +v).
inline cv::Matx23d viewMap(double angle_rad, const cv::Point2d& offset, const cv::Point2d& centre) {
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  return cv::Matx23d(c, -s, centre.x + offset.x - (c * centre.x - s * centre.y),  //
                     s, c, centre.y + offset.y - (s * centre.x + c * centre.y));
}

inline cv::Point2d applyMap(const cv::Matx23d& M, const cv::Point2d& p) {
  return cv::Point2d(M(0, 0) * p.x + M(0, 1) * p.y + M(0, 2), M(1, 0) * p.x + M(1, 1) * p.y + M(1, 2));
}

inline cv::Matx23d invertMap(const cv::Matx23d& M) {
  cv::Matx23d inverse;
  cv::invertAffineTransform(M, inverse);
  return inverse;
}

/// Where a point u1 of view 1 lies in view 2.
inline cv::Point2d mapBetweenViews(const cv::Matx23d& M1, const cv::Matx23d& M2, const cv::Point2d& u1) {
  return applyMap(invertMap(M2), applyMap(M1, u1));
}

/// Size of the synthetic views (the benchmark size).
inline cv::Size syntheticViewSize() { return cv::Size(640, 400); }

/// A distortion-free pinhole camera for the synthetic views: 640 x 400 px,
/// f = 400 px, principal point at the image centre.
inline std::shared_ptr<const CameraModel> syntheticCamera() {
  CameraIntrinsics k;
  k.distortion = DistortionModel::kRadtan;
  k.fx = k.fy = 400.0;
  k.cx = 319.5;
  k.cy = 199.5;
  k.width = 640;
  k.height = 400;
  k.distortion_coeffs = {0.0, 0.0, 0.0, 0.0};
  return makeCamera(k);
}

/// The principal point of syntheticCamera(), centre of the views' rotations.
inline cv::Point2d syntheticPrincipalPoint() { return cv::Point2d(319.5, 199.5); }

}  // namespace skidvio::test
