#include "filter/manifold_surface.h"

namespace skidvio {

Mat2 manifoldA(const Vec6& m) {
  Mat2 A;
  A << m(ManifoldParam::kA1), m(ManifoldParam::kA2), m(ManifoldParam::kA2), m(ManifoldParam::kA3);
  return A;
}

Vec2 manifoldB(const Vec6& m) { return Vec2(m(ManifoldParam::kB1), m(ManifoldParam::kB2)); }

double manifoldValue(const Vec6& m, const Vec3& q_A, Mat13* d_value_d_q, Mat16* d_value_d_m) {
  const Vec2 s = q_A.head<2>();
  const double u = s.x(), v = s.y();
  const Mat2 A = manifoldA(m);
  const Vec2 B = manifoldB(m);
  if (d_value_d_q) {
    const Vec2 slope = A * s + B;
    *d_value_d_q << slope.x(), slope.y(), 1.0;
  }
  if (d_value_d_m) *d_value_d_m << 0.5 * u * u, u * v, 0.5 * v * v, u, v, 1.0;
  return 0.5 * s.dot(A * s) + B.dot(s) + q_A.z() + m(ManifoldParam::kC);
}

double manifoldHeight(const Vec6& m, const Vec2& s_A) {
  return -manifoldValue(m, Vec3(s_A.x(), s_A.y(), 0.0));
}

Vec3 manifoldGradient(const Vec6& m, const Vec2& s_A, Mat32* d_g_d_s, Mat36* d_g_d_m) {
  const Mat2 A = manifoldA(m);
  const Vec2 slope = A * s_A + manifoldB(m);
  if (d_g_d_s) {
    d_g_d_s->topRows<2>() = A;
    d_g_d_s->row(2).setZero();
  }
  if (d_g_d_m) {
    const double u = s_A.x(), v = s_A.y();
    // g_x = a1 u + a2 v + b1,  g_y = a2 u + a3 v + b2,  g_z = 1.
    *d_g_d_m << u, v, 0.0, 1.0, 0.0, 0.0,
                0.0, u, v, 0.0, 1.0, 0.0,
                0.0, 0.0, 0.0, 0.0, 0.0, 0.0;
  }
  return Vec3(slope.x(), slope.y(), 1.0);
}

}  // namespace skidvio
