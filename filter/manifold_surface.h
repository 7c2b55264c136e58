#pragma once
/// The quadratic ground surface of the manifold constraint (DESIGN.md
/// section 7, paper eq. manifold; docs/ground_manifold.md).
///
/// In the coordinates q = [u, v, w] = p_G - p_G_A of an anchor A (origin
/// p_G_A, axes those of G; filter/manifold_anchor.h), with s = [u, v]:
///
///   M(q) = 1/2 s^T A s + B^T s + w + c,   A = [a1 a2; a2 a3],  B = [b1; b2],
///   m = [a1 a2 a3 b1 b2 c]
///
/// The surface is M(q) = 0, i.e. the height w = -(1/2 s^T A s + B^T s + c);
/// M itself is the signed vertical distance of q above the surface (m).
/// Units: a in 1/m, b dimensionless (slope), c in m.
#include "core/types.h"

namespace skidvio {

using Mat36 = Eigen::Matrix<double, 3, 6>;
using Mat26 = Eigen::Matrix<double, 2, 6>;
using Mat16 = Eigen::Matrix<double, 1, 6>;
using Mat13 = Eigen::Matrix<double, 1, 3>;

/// Offsets of the manifold parameters in m; code never says m(3).
struct ManifoldParam {
  static constexpr int kA1 = 0;  ///< 1/m
  static constexpr int kA2 = 1;  ///< 1/m
  static constexpr int kA3 = 2;  ///< 1/m
  static constexpr int kB1 = 3;  ///< slope, -dz/dx at the anchor
  static constexpr int kB2 = 4;  ///< slope, -dz/dy at the anchor
  static constexpr int kC = 5;   ///< m, minus the surface height at the anchor
  static constexpr int kDim = 6;
};

/// A = [a1 a2; a2 a3] of m.
Mat2 manifoldA(const Vec6& m);
/// B = [b1; b2] of m.
Vec2 manifoldB(const Vec6& m);

/// M(q) for q in anchor coordinates (m); optional Jacobians
/// d M / d q = [A s + B; 1]^T and d M / d m = [u^2/2, u v, v^2/2, u, v, 1].
double manifoldValue(const Vec6& m, const Vec3& q_A, Mat13* d_value_d_q = nullptr, Mat16* d_value_d_m = nullptr);

/// The surface height w(s) = -(1/2 s^T A s + B^T s + c) at s = [u, v] (anchor coordinates, m).
double manifoldHeight(const Vec6& m, const Vec2& s_A);

/// The (unnormalized) gradient g = grad M = [A s + B; 1] at s (anchor
/// coordinates); it points up, along the surface normal. Optional Jacobians
/// d g / d s (3x2, [A; 0]) and d g / d m (3x6).
Vec3 manifoldGradient(const Vec6& m, const Vec2& s_A, Mat32* d_g_d_s = nullptr, Mat36* d_g_d_m = nullptr);

}  // namespace skidvio
