#pragma once
/// The local anchor of the ground manifold and its exact re-anchoring
/// (DESIGN.md section 7; docs/ground_manifold.md "Anchor").
///
/// The quadratic of filter/manifold_surface.h is only valid near the robot,
/// so m is expressed in the coordinates q = p_G - p_G_A of an anchor A that
/// follows the robot (axes those of G, only the origin moves). Moving the
/// origin by delta = [d; dz] (d horizontal) describes the SAME point set with
///
///   A' = A,   B' = B + A d,   c' = c + 1/2 d^T A d + B^T d + dz,
///
/// an affine map of m (so the covariance transform J P J^T is exact, not a
/// linearization), with
///
///   J = d m'/d m = [ I3                        0    0
///                    [dx dy 0; 0 dx dy]        I2   0
///                    [dx^2/2, dx dy, dy^2/2]   d^T  1 ].
#include "core/types.h"
#include "filter/manifold_surface.h"

namespace skidvio {

/// Origin of the manifold's coordinates. Not estimated: a constant chosen
/// when the manifold is (re-)anchored; q_A = p_G - p_G_A.
struct ManifoldAnchor {
  Vec3 p_G_A = Vec3::Zero();  ///< anchor origin in G, m (axes parallel to G)

  /// q_A of a point p_G, m.
  Vec3 toAnchor(const Vec3& p_G) const { return p_G - p_G_A; }
};

/// The parameters m' of the same surface in the coordinates of an origin
/// moved by delta_A = [dx, dy, dz] (old anchor coordinates, m); exact.
/// d_new_d_old (optional): the Jacobian J of the file comment (depends only on d).
Vec6 shiftManifoldOrigin(const Vec6& m, const Vec3& delta_A, Mat6* d_new_d_old = nullptr);

/// A re-anchoring: the new anchor, the surface's parameters in it and d m'/d m.
struct ManifoldReanchoring {
  ManifoldAnchor anchor;
  Vec6 m = Vec6::Zero();
  Mat6 d_new_d_old = Mat6::Identity();
};

/// Moves the anchor horizontally to xy_G_new (x, y in G, m), with its height
/// on the surface described by m, so that c' = 0 exactly: the new anchor is
/// a point of the estimated surface. The height offset dz is a constant of
/// the new anchor (computed from m once), so d_new_d_old is the Jacobian of
/// shiftManifoldOrigin at fixed delta.
ManifoldReanchoring reanchorManifold(const Vec6& m, const ManifoldAnchor& anchor, const Vec2& xy_G_new);

}  // namespace skidvio
