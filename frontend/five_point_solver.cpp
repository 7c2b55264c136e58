#include "frontend/five_point_solver.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>

#include <cmath>

namespace skidvio {

namespace {

/// A polynomial of degree at most 3 in the null-space coefficients (x, y, z)
/// of E = x X + y Y + z Z + W: the coefficients of the monomials in the
/// order of kMonomials.
using Poly = Eigen::Matrix<double, 20, 1>;

struct Monomial {
  int x, y, z;
};

/// The cubic monomials first (the ten the elimination removes), then the
/// basis of the quotient ring: x^2, xy, y^2, xz, yz, z^2, x, y, z, 1.
constexpr Monomial kMonomials[20] = {{3, 0, 0}, {2, 1, 0}, {1, 2, 0}, {0, 3, 0}, {2, 0, 1}, {1, 1, 1}, {0, 2, 1},
                                     {1, 0, 2}, {0, 1, 2}, {0, 0, 3}, {2, 0, 0}, {1, 1, 0}, {0, 2, 0}, {1, 0, 1},
                                     {0, 1, 1}, {0, 0, 2}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, 0}};
constexpr int kX = 16, kY = 17, kZ = 18, kOne = 19;

constexpr int monomialIndex(int x, int y, int z) {
  for (int i = 0; i < 20; ++i)
    if (kMonomials[i].x == x && kMonomials[i].y == y && kMonomials[i].z == z) return i;
  return -1;  // degree above 3
}

/// kProduct[i][j]: the index of monomial i times monomial j, -1 above degree 3.
struct ProductTable {
  int index[20][20];
  constexpr ProductTable() : index() {
    for (int i = 0; i < 20; ++i)
      for (int j = 0; j < 20; ++j)
        index[i][j] = monomialIndex(kMonomials[i].x + kMonomials[j].x, kMonomials[i].y + kMonomials[j].y,
                                    kMonomials[i].z + kMonomials[j].z);
  }
};
constexpr ProductTable kProduct;

/// p * q, where their product has degree at most 3.
Poly multiply(const Poly& p, const Poly& q) {
  Poly r = Poly::Zero();
  for (int i = 0; i < 20; ++i) {
    if (p(i) == 0.0) continue;
    for (int j = 0; j < 20; ++j)
      if (q(j) != 0.0) r(kProduct.index[i][j]) += p(i) * q(j);
  }
  return r;
}

}  // namespace

int fivePointEssential(const std::array<Vec2, 5>& a, const std::array<Vec2, 5>& b, std::array<Mat3, 10>& E) {
  // The constraint b^T E a = 0 in the entries of E (row major), one column a pair.
  Eigen::Matrix<double, 9, 5> At;
  for (int k = 0; k < 5; ++k) {
    const Vec2& p = a[static_cast<std::size_t>(k)];
    const Vec2& q = b[static_cast<std::size_t>(k)];
    At.col(k) << q.x() * p.x(), q.x() * p.y(), q.x(), q.y() * p.x(), q.y() * p.y(), q.y(), p.x(), p.y(), 1.0;
  }
  // The last four columns of Q in A^T = QR span A's null space.
  const Eigen::HouseholderQR<Eigen::Matrix<double, 9, 5>> qr(At);
  const Eigen::Matrix<double, 9, 9> Q = qr.householderQ();
  const Eigen::Matrix<double, 9, 4> basis = Q.rightCols<4>();  // X, Y, Z, W

  // The entries of E as linear polynomials.
  Poly e[3][3];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      Poly& p = e[i][j];
      p.setZero();
      p(kX) = basis(3 * i + j, 0);
      p(kY) = basis(3 * i + j, 1);
      p(kZ) = basis(3 * i + j, 2);
      p(kOne) = basis(3 * i + j, 3);
    }
  }
  Poly EEt[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = i; j < 3; ++j) {
      EEt[i][j] = multiply(e[i][0], e[j][0]) + multiply(e[i][1], e[j][1]) + multiply(e[i][2], e[j][2]);
      EEt[j][i] = EEt[i][j];
    }
  const Poly trace = EEt[0][0] + EEt[1][1] + EEt[2][2];

  // Ten cubic constraints, one a row: the nine of 2 E E^T E - tr(E E^T) E, then det(E).
  Eigen::Matrix<double, 10, 20> M;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const Poly c = 2.0 * (multiply(EEt[i][0], e[0][j]) + multiply(EEt[i][1], e[1][j]) + multiply(EEt[i][2], e[2][j])) -
                     multiply(trace, e[i][j]);
      M.row(3 * i + j) = c.transpose();
    }
  const Poly det = multiply(e[0][0], multiply(e[1][1], e[2][2]) - multiply(e[1][2], e[2][1])) -
                   multiply(e[0][1], multiply(e[1][0], e[2][2]) - multiply(e[1][2], e[2][0])) +
                   multiply(e[0][2], multiply(e[1][0], e[2][1]) - multiply(e[1][1], e[2][0]));
  M.row(9) = det.transpose();

  // Gauss-Jordan: each cubic monomial m_i = -B.row(i) * basis monomials.
  const Eigen::PartialPivLU<Eigen::Matrix<double, 10, 10>> lu(M.leftCols<10>());
  const Eigen::Matrix<double, 10, 10> B = lu.solve(M.rightCols<10>());
  if (!B.allFinite()) return 0;

  // Multiplication by x on the basis [x^2, xy, y^2, xz, yz, z^2, x, y, z, 1]:
  // x^3, x^2y, xy^2, x^2z, xyz, xz^2 from the elimination, x^2, xy, xz, x
  // from the basis itself.
  Eigen::Matrix<double, 10, 10> action = Eigen::Matrix<double, 10, 10>::Zero();
  const int eliminated[6] = {0, 1, 2, 4, 5, 7};
  for (int r = 0; r < 6; ++r) action.row(r) = -B.row(eliminated[r]);
  action(6, 0) = 1.0;
  action(7, 1) = 1.0;
  action(8, 3) = 1.0;
  action(9, 6) = 1.0;

  const Eigen::EigenSolver<Eigen::Matrix<double, 10, 10>> eigen(action);
  if (eigen.info() != Eigen::Success) return 0;
  int count = 0;
  for (int k = 0; k < 10; ++k) {
    if (eigen.eigenvalues()(k).imag() != 0.0) continue;  // a complex pair: no real solution
    const Eigen::Matrix<double, 10, 1> v = eigen.eigenvectors().col(k).real();
    if (std::abs(v(9)) < 1e-12 * v.norm()) continue;  // a solution at infinity
    const double x = v(6) / v(9), y = v(7) / v(9), z = v(8) / v(9);
    const Eigen::Matrix<double, 9, 1> e9 = x * basis.col(0) + y * basis.col(1) + z * basis.col(2) + basis.col(3);
    Mat3& out = E[static_cast<std::size_t>(count)];
    out << e9(0), e9(1), e9(2), e9(3), e9(4), e9(5), e9(6), e9(7), e9(8);
    const double norm = out.norm();
    if (!(norm > 0.0) || !out.allFinite()) continue;
    out /= norm;
    ++count;
  }
  return count;
}

}  // namespace skidvio
