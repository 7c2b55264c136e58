#include "filter/feature_elimination.h"

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <cmath>
#include <stdexcept>
#include <string>

namespace skidvio {
namespace {

constexpr int kC = kPoseDim;  // columns of one clone in H_x: [dtheta; dp]
using Mat63 = Eigen::Matrix<double, kC, 3>;
using MatX3 = Eigen::Matrix<double, Eigen::Dynamic, 3>;
// [H_f r] of one track (the ground row included), its rows bounded at compile time by the longest
// track (kMaxFeatureObservations): Eigen's Householder steps then keep their
// temporaries on the stack, not the heap.
using BoundedX4 = Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::ColMajor, kMaxFeatureRows, 4>;

// Throws unless fj has n >= 2 observations with consistent sizes (2n rows,
// or 2n + 1 with a ground row) and every clone column fits a dim x dim matrix.
int checkFeature(const FeatureJacobian& fj, const FeatureColumns& columns, Eigen::Index dim, const char* who) {
  const Eigen::Index rows = fj.r.size();
  const int n = static_cast<int>(columns.clone.size());
  const Eigen::Index ground = fj.hasGroundRow() ? 1 : 0;
  if (fj.H_x.rows() != 2 * n || rows != 2 * n + ground || fj.H_f.rows() != rows || fj.H_f.cols() != 3 ||
      fj.ground_observation >= n) {
    throw std::invalid_argument(std::string(who) + ": r has " + std::to_string(rows) + " rows, H_x " +
                                std::to_string(fj.H_x.rows()) + "x" + std::to_string(fj.H_x.cols()) + ", H_f " +
                                std::to_string(fj.H_f.rows()) + "x" + std::to_string(fj.H_f.cols()) + ", ground row " +
                                std::to_string(fj.ground_observation) + ", for " + std::to_string(n) +
                                " clone columns");
  }
  if (n < 2) throw std::invalid_argument(std::string(who) + ": needs at least 2 observations (4 rows)");
  if (n > kMaxFeatureObservations)
    throw std::invalid_argument(std::string(who) + ": more than " + std::to_string(kMaxFeatureObservations) +
                                " observations");
  for (const int c : columns.clone) {
    if (c < 0 || c + kC > dim) {
      throw std::invalid_argument(std::string(who) + ": clone column " + std::to_string(c) +
                                  " outside the matrix of dimension " + std::to_string(dim));
    }
  }
  if (columns.ground_offset >= dim) {
    throw std::invalid_argument(std::string(who) + ": ground offset column " + std::to_string(columns.ground_offset) +
                                " outside the matrix of dimension " + std::to_string(dim));
  }
  return n;
}

// Whether the ground row has its entry in the ground offset's column.
bool hasOffsetEntry(const FeatureJacobian& fj, const FeatureColumns& columns) {
  return fj.hasGroundRow() && columns.ground_offset >= 0;
}

}  // namespace

void addEliminatedFeature(const FeatureJacobian& fj, const FeatureColumns& columns, MatX* Lambda, VecX* g,
                          FeatureEliminationScratch* scratch) {
  if (Lambda->rows() != Lambda->cols() || g->size() != Lambda->rows()) {
    throw std::invalid_argument("addEliminatedFeature: Lambda is " + std::to_string(Lambda->rows()) + "x" +
                                std::to_string(Lambda->cols()) + ", g " + std::to_string(g->size()));
  }
  const int n = checkFeature(fj, columns, Lambda->rows(), "addEliminatedFeature");
  const Eigen::Index rows = fj.r.size();
  FeatureEliminationScratch local;
  FeatureEliminationScratch& w = scratch != nullptr ? *scratch : local;
  // One Householder QR of [H_f r]: Q^T [H_f r] = [R_f  Q1^T r; 0  *], so the
  // same factorization gives Q1 (the first 3 columns of Q) and Q1^T r.
  BoundedX4 Hf_r(rows, 4);
  Hf_r << fj.H_f, fj.r;
  const Eigen::HouseholderQR<Eigen::Ref<BoundedX4>> qr(Hf_r);  // in place
  {
    // Q1 = Q [I_3; 0], applied as to a MatX (dynamic columns) with a fixed
    // workspace: a Dynamic x 3 destination takes other product kernels, whose
    // rounding differs from the MatX product this replaced.
    auto Q = w.Q1.view<MatX>(rows, 3);
    Q.setIdentity();
    Eigen::Matrix<double, 1, Eigen::Dynamic, Eigen::RowMajor, 1, 3> reflector_work(3);
    qr.householderQ().applyThisOnTheLeft(Q, reflector_work);
  }
  const auto Q1 = w.Q1.view<MatX3>(rows);  // the same storage
  const Vec3 Q1t_r = qr.matrixQR().col(3).head<3>();

  // U = H_x^T Q1, block k = H_k^T Q1(2k:2k+1, :) (H_x is block diagonal),
  // plus the ground row's part on its clone.
  auto& U = w.U;
  U.resize(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    const auto H_k = fj.H_x.middleRows<2>(2 * k);
    U[static_cast<std::size_t>(k)].noalias() = H_k.transpose() * Q1.middleRows<2>(2 * k);
  }
  if (fj.hasGroundRow()) {
    const std::size_t k = static_cast<std::size_t>(fj.ground_observation);
    U[k].noalias() += fj.ground_H_x.transpose() * Q1.row(2 * n);
    g->segment<kC>(columns.clone[k]).noalias() += fj.ground_H_x.transpose() * fj.r(2 * n);
    Lambda->block<kC, kC>(columns.clone[k], columns.clone[k]).noalias() += fj.ground_H_x.transpose() * fj.ground_H_x;
  }
  for (int k = 0; k < n; ++k) {
    const std::size_t sk = static_cast<std::size_t>(k);
    const int ck = columns.clone[sk];
    const auto H_k = fj.H_x.middleRows<2>(2 * k);
    g->segment<kC>(ck).noalias() += H_k.transpose() * fj.r.segment<2>(2 * k) - U[sk] * Q1t_r;
    // Block (k, l) of H_x^T H_x - U U^T, for the pairs that land in the lower
    // block triangle. Over all ordered pairs, so that two observations of one
    // clone (equal columns) add both of their cross terms.
    for (int l = 0; l < n; ++l) {
      const std::size_t sl = static_cast<std::size_t>(l);
      const int cl = columns.clone[sl];
      if (ck < cl) continue;
      auto block = Lambda->block<kC, kC>(ck, cl);
      block.noalias() -= U[sk] * U[sl].transpose();
      if (k == l) block.noalias() += H_k.transpose() * H_k;
    }
  }
  if (hasOffsetEntry(fj, columns)) {
    // The offset's row and column of H_x^T H_x - U U^T and of g: its H_x
    // entry a is on the ground row only, so its row of U is a Q1(2n, :).
    const int o = columns.ground_offset;
    const double a = fj.ground_H_offset;
    const Eigen::Matrix<double, 1, 3> U_o = a * Q1.row(2 * n);
    (*g)(o) += a * fj.r(2 * n) - U_o.dot(Q1t_r);
    (*Lambda)(o, o) += a * a - U_o.squaredNorm();
    for (int l = 0; l < n; ++l) {
      const std::size_t sl = static_cast<std::size_t>(l);
      Eigen::Matrix<double, 1, kC> cross = -U_o * U[sl].transpose();
      if (l == fj.ground_observation) cross += a * fj.ground_H_x;
      const int cl = columns.clone[sl];
      if (o > cl) {
        Lambda->block<1, kC>(o, cl) += cross;
      } else {
        Lambda->block<kC, 1>(cl, o) += cross.transpose();
      }
    }
  }
}

void projectedRowsInto(const FeatureJacobian& fj, const FeatureColumns& columns, Eigen::Ref<MatX> H_rows,
                       Eigen::Ref<VecX> r_rows, FeatureEliminationScratch* scratch) {
  const int n = checkFeature(fj, columns, H_rows.cols(), "projectedRowsInto");
  const Eigen::Index rows = fj.r.size();
  if (H_rows.rows() != rows - 3 || r_rows.size() != rows - 3)
    throw std::invalid_argument("projectedRowsInto: H_rows has " + std::to_string(H_rows.rows()) + " rows, r_rows " +
                                std::to_string(r_rows.size()) + ", for " + std::to_string(rows - 3) +
                                " projected rows");
  FeatureEliminationScratch local;
  FeatureEliminationScratch& w = scratch != nullptr ? *scratch : local;
  // Q^T of the Householder QR of [H_f r], as in addEliminatedFeature: its
  // rows 3.. are N^T (the 4th reflector acts within them only, so they still
  // span the left nullspace of H_f), and Q^T r below row 3 is (x, 0, ..., 0).
  BoundedX4 Hf_r(rows, 4);
  Hf_r << fj.H_f, fj.r;
  const Eigen::HouseholderQR<Eigen::Ref<BoundedX4>> qr(Hf_r);
  auto H = w.H_x.view<MatX>(rows, H_rows.cols());
  H.setZero();
  for (int k = 0; k < n; ++k) H.block<2, kC>(2 * k, columns.clone[static_cast<std::size_t>(k)]) += fj.H_x.middleRows<2>(2 * k);
  if (fj.hasGroundRow()) H.block<1, kC>(2 * n, columns.clone[static_cast<std::size_t>(fj.ground_observation)]) = fj.ground_H_x;
  if (hasOffsetEntry(fj, columns)) H(2 * n, columns.ground_offset) = fj.ground_H_offset;
  // At most kMaxFeatureObservations clones and the offset wide: the reflectors' work row on the stack.
  constexpr int kMaxCols = kC * kMaxFeatureObservations + 1;
  if (H.cols() > kMaxCols)
    throw std::invalid_argument("projectedRowsInto: more than " + std::to_string(kMaxCols) + " columns");
  Eigen::Matrix<double, 1, Eigen::Dynamic, Eigen::RowMajor, 1, kMaxCols> reflector_work(H.cols());
  qr.householderQ().adjoint().applyThisOnTheLeft(H, reflector_work);
  H_rows = H.bottomRows(rows - 3);
  r_rows = qr.matrixQR().col(3).tail(rows - 3);
  r_rows.tail(rows - 4).setZero();  // below the diagonal: the reflectors' storage, not Q^T r
}

MatX featureResidualCovariance(const FeatureJacobian& fj, const MatX& P_clones, const FeatureColumns& columns,
                               double variance) {
  MatX C(fj.r.size(), fj.r.size());
  featureResidualCovarianceInto(fj, P_clones, columns, variance, C);
  return C;
}

void featureResidualCovarianceInto(const FeatureJacobian& fj, const MatX& P_clones, const FeatureColumns& columns,
                                   double variance, Eigen::Ref<MatX> C) {
  if (P_clones.rows() != P_clones.cols()) throw std::invalid_argument("featureResidualCovariance: P is not square");
  const int n = checkFeature(fj, columns, P_clones.rows(), "featureResidualCovariance");
  const Eigen::Index rows = fj.r.size();
  if (C.rows() != rows || C.cols() != rows)
    throw std::invalid_argument("featureResidualCovariance: C is not as large as the feature's rows");
  for (int k = 0; k < n; ++k) {
    const auto H_k = fj.H_x.middleRows<2>(2 * k);
    for (int l = 0; l <= k; ++l) {
      const auto H_l = fj.H_x.middleRows<2>(2 * l);
      const Eigen::Matrix<double, 2, kC> HP = H_k * P_clones.block<kC, kC>(columns.clone[static_cast<std::size_t>(k)],
                                                                         columns.clone[static_cast<std::size_t>(l)]);
      const Mat2 C_kl = HP * H_l.transpose();
      C.block<2, 2>(2 * k, 2 * l) = C_kl;
      C.block<2, 2>(2 * l, 2 * k) = C_kl.transpose();
    }
  }
  if (fj.hasGroundRow()) {
    // Row 2n: H_g P_(g,l) H_l^T for every observation l, and H_g P_gg H_g^T,
    // with H_g the ground row (its clone's part and, in the layout, a in the offset's column o).
    const int cg = columns.clone[static_cast<std::size_t>(fj.ground_observation)];
    const bool offset = hasOffsetEntry(fj, columns);
    const int o = columns.ground_offset;
    const double a = fj.ground_H_offset;
    for (int l = 0; l < n; ++l) {
      const int cl = columns.clone[static_cast<std::size_t>(l)];
      Eigen::Matrix<double, 1, kC> HP = fj.ground_H_x * P_clones.block<kC, kC>(cg, cl);
      if (offset) HP += a * P_clones.block<1, kC>(o, cl);
      C.block<1, 2>(2 * n, 2 * l) = HP * fj.H_x.middleRows<2>(2 * l).transpose();
      C.block<2, 1>(2 * l, 2 * n) = C.block<1, 2>(2 * n, 2 * l).transpose();
    }
    C(2 * n, 2 * n) = (fj.ground_H_x * P_clones.block<kC, kC>(cg, cg) * fj.ground_H_x.transpose()).value();
    if (offset) {
      C(2 * n, 2 * n) += 2.0 * a * fj.ground_H_x.dot(P_clones.block<1, kC>(o, cg)) + a * a * P_clones(o, o);
    }
  }
  // The diagonal blocks H_k P_kk H_k^T are symmetric up to rounding: make
  // them exact (0.5 (C + C^T) entry by entry, without a temporary).
  for (Eigen::Index j = 0; j < C.cols(); ++j) {
    for (Eigen::Index i = j + 1; i < C.rows(); ++i) C(i, j) = C(j, i) = 0.5 * (C(i, j) + C(j, i));
  }
  C.diagonal().array() += variance;
}

bool projectedMahalanobisSquared(const MatX& C, const Eigen::Ref<const MatX>& H_f, const Eigen::Ref<const VecX>& r,
                                 double* d2) {
  MatX C_factor = C;
  return projectedMahalanobisSquaredInPlace(C_factor, H_f, r, d2);
}

bool projectedMahalanobisSquaredInPlace(Eigen::Ref<MatX> C, const Eigen::Ref<const MatX>& H_f,
                                        const Eigen::Ref<const VecX>& r, double* d2) {
  const Eigen::Index rows = r.size();
  if (C.rows() != rows || C.cols() != rows || H_f.rows() != rows || H_f.cols() != 3) {
    throw std::invalid_argument("projectedMahalanobisSquared: C is " + std::to_string(C.rows()) + "x" +
                                std::to_string(C.cols()) + ", H_f " + std::to_string(H_f.rows()) + "x" +
                                std::to_string(H_f.cols()) + ", r " + std::to_string(rows));
  }
  if (rows < 4) throw std::invalid_argument("projectedMahalanobisSquared: needs at least 4 rows");
  if (rows > kMaxFeatureRows)
    throw std::invalid_argument("projectedMahalanobisSquared: more than kMaxFeatureRows rows");
  const Eigen::LLT<Eigen::Ref<MatX>> llt(C);  // in place
  if (llt.info() != Eigen::Success) return false;
  // Whitened [H_f r]; the least-squares residual of r on H_f in the C^-1 metric
  // is |R(3, 3)| of its QR factor (Q^T [A b] = [R_A  Q1^T b; 0  |b - A y*|; 0  0]
  // up to the sign of that entry), with no cancellation.
  BoundedX4 w(rows, 4);
  w << H_f, r;
  llt.matrixL().solveInPlace(w);
  const Eigen::HouseholderQR<Eigen::Ref<BoundedX4>> qr(w);  // in place
  const double rho = qr.matrixQR()(3, 3);
  if (!std::isfinite(rho)) return false;
  *d2 = rho * rho;
  return true;
}

}  // namespace skidvio
