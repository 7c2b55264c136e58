#pragma once
/// 3-vectors and 3x3 matrices over any scalar (double or Jet), for the
/// simulator's templated kinematics. Small and plain on purpose: Eigen with a
/// custom scalar would work too, but these few operations are all we need.
#include <array>

#include "core/types.h"
#include "tools/sim/taylor_jet.h"

namespace skidvio::sim {

template <class T>
using V3 = std::array<T, 3>;
template <class T>
using M3 = std::array<std::array<T, 3>, 3>;  ///< row-major: m[row][col]

template <class T>
M3<T> identity3() {
  M3<T> m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m[r][c] = T(r == c ? 1.0 : 0.0);
  return m;
}

template <class T>
M3<T> matMul(const M3<T>& a, const M3<T>& b) {
  M3<T> m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m[r][c] = a[r][0] * b[0][c] + a[r][1] * b[1][c] + a[r][2] * b[2][c];
  return m;
}
/// a^T b.
template <class T>
M3<T> matTransposeMul(const M3<T>& a, const M3<T>& b) {
  M3<T> m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m[r][c] = a[0][r] * b[0][c] + a[1][r] * b[1][c] + a[2][r] * b[2][c];
  return m;
}
template <class T>
V3<T> matVec(const M3<T>& a, const V3<T>& v) {
  return {a[0][0] * v[0] + a[0][1] * v[1] + a[0][2] * v[2], a[1][0] * v[0] + a[1][1] * v[1] + a[1][2] * v[2],
          a[2][0] * v[0] + a[2][1] * v[1] + a[2][2] * v[2]};
}
/// a * v for a constant vector v.
template <class T>
V3<T> matVec(const M3<T>& a, const Vec3& v) {
  return {a[0][0] * v.x() + a[0][1] * v.y() + a[0][2] * v.z(), a[1][0] * v.x() + a[1][1] * v.y() + a[1][2] * v.z(),
          a[2][0] * v.x() + a[2][1] * v.y() + a[2][2] * v.z()};
}
/// Vector of the skew-symmetric part of m: unskew((m - m^T) / 2).
template <class T>
V3<T> unskewPart(const M3<T>& m) {
  return {(m[2][1] - m[1][2]) * 0.5, (m[0][2] - m[2][0]) * 0.5, (m[1][0] - m[0][1]) * 0.5};
}
/// Element-wise time derivative of a matrix jet.
template <int N>
M3<Jet<N>> derivativeJet(const M3<Jet<N + 1>>& m) {
  M3<Jet<N>> d;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) d[r][c] = derivativeJet<N>(m[r][c]);
  return d;
}

/// Rotation about z by psi.
template <class T>
M3<T> rotZ(const T& psi) {
  T s, c;
  sincos(psi, s, c);
  M3<T> m = identity3<T>();
  m[0][0] = c;
  m[0][1] = -s;
  m[1][0] = s;
  m[1][1] = c;
  return m;
}

inline Mat3 toEigen(const M3<double>& m) {
  Mat3 e;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) e(r, c) = m[r][c];
  return e;
}
/// k-th derivative (k! c[k]) of each element of a matrix jet.
template <int N>
Mat3 derivativeOf(const M3<Jet<N>>& m, int k) {
  Mat3 e;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) e(r, c) = m[r][c].derivative(k);
  return e;
}
template <int N>
Vec3 derivativeOf(const V3<Jet<N>>& v, int k) {
  return Vec3(v[0].derivative(k), v[1].derivative(k), v[2].derivative(k));
}

}  // namespace skidvio::sim
