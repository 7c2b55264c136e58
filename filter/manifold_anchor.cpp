#include "filter/manifold_anchor.h"

namespace skidvio {

Vec6 shiftManifoldOrigin(const Vec6& m, const Vec3& delta_A, Mat6* d_new_d_old) {
  using P = ManifoldParam;
  const Vec2 d = delta_A.head<2>();
  const Mat2 A = manifoldA(m);
  const Vec2 B = manifoldB(m);
  // A point q = q' + delta: M(q) = 1/2 s'^T A s' + (A d + B)^T s' + w' + (1/2 d^T A d + B^T d + dz + c).
  Vec6 m_new = m;
  m_new.segment<2>(P::kB1) = B + A * d;
  m_new(P::kC) = m(P::kC) + 0.5 * d.dot(A * d) + B.dot(d) + delta_A.z();
  if (d_new_d_old) {
    const double dx = d.x(), dy = d.y();
    Mat6& J = *d_new_d_old;
    J.setIdentity();
    J.block<2, 3>(P::kB1, P::kA1) << dx, dy, 0.0, 0.0, dx, dy;
    J.block<1, 3>(P::kC, P::kA1) << 0.5 * dx * dx, dx * dy, 0.5 * dy * dy;
    J.block<1, 2>(P::kC, P::kB1) << dx, dy;
  }
  return m_new;
}

ManifoldReanchoring reanchorManifold(const Vec6& m, const ManifoldAnchor& anchor, const Vec2& xy_G_new) {
  const Vec2 d = xy_G_new - anchor.p_G_A.head<2>();
  const Vec3 delta_A(d.x(), d.y(), manifoldHeight(m, d));
  ManifoldReanchoring out;
  out.anchor.p_G_A = anchor.p_G_A + delta_A;
  out.m = shiftManifoldOrigin(m, delta_A, &out.d_new_d_old);
  out.m(ManifoldParam::kC) = 0.0;  // exact in theory; removes the rounding
  return out;
}

}  // namespace skidvio
