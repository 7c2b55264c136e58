#pragma once
/// Eliminating the feature from one track's measurement in normal-equation
/// form: what the MSCKF updater needs of the left-nullspace projection
/// (DESIGN.md section 8; docs/msckf_update.md "The updater"), without forming
/// the projected rows.
///
/// For r ~= H_x dx + H_f dp_f + n (2n rows, n ~ N(0, sigma^2 I)) and N an
/// orthonormal basis of the left nullspace of H_f, the projected measurement is
/// H_o = N^T H_x, r_o = N^T r (test/support/nullspace_projection.h). With Q1 (2n x 3) an
/// orthonormal basis of range(H_f), N N^T = I - Q1 Q1^T, so
///
///   H_o^T H_o = H_x^T H_x - U U^T,   H_o^T r_o = H_x^T r - U (Q1^T r),   U = H_x^T Q1,
///
/// where H_x^T H_x is block diagonal (one 2x6 block H_k per observation): a
/// few 6x6 blocks and a rank-3 correction instead of rotating 2n x 6n rows.
/// A ground row (FeatureJacobian::hasGroundRow, ground_feature.h) is one
/// more row on one clone: it adds to that clone's block and to U; every
/// count below of 2n rows is then 2n + 1. With the ground offset z_O_ground
/// in the layout (FeatureColumns::ground_offset) that row has one more
/// entry, in the offset's column: one more row of U and of H_x^T H_x.
#include <utility>
#include <vector>

#include "core/matrix_buffer.h"
#include "core/types.h"
#include "filter/msckf_feature_jacobian.h"

namespace skidvio {

/// Work storage of the functions below, kept by a caller that eliminates a
/// feature every keyframe (the MSCKF updater) so that they do not allocate.
struct FeatureEliminationScratch {
  MatrixBuffer Q1;    ///< 2n x 3
  MatrixBuffer H_x;   ///< 2n x width: H_x laid out in the update's columns (projectedRowsInto)
  std::vector<Eigen::Matrix<double, kPoseDim, 3>, Eigen::aligned_allocator<Eigen::Matrix<double, kPoseDim, 3>>> U;
};

/// Where one feature's unknowns sit in the matrices of its update: `clone[k]`
/// is the first column of the clone of observation k (error [dtheta; dp]);
/// `ground_offset` the column of z_O_ground, or -1 when the layout has none
/// (a ground row's offset entry, fj.ground_H_offset, is then left out).
/// Implicit from the clone columns alone, for layouts without the offset.
struct FeatureColumns {
  std::vector<int> clone;
  int ground_offset = -1;
  FeatureColumns() = default;
  FeatureColumns(std::vector<int> clone_columns, int ground_offset_column = -1)  // NOLINT(runtime/explicit)
      : clone(std::move(clone_columns)), ground_offset(ground_offset_column) {}
};

/// Adds one feature's H_o^T H_o to `Lambda` and H_o^T r_o to `g` (the normal
/// equations of the stacked projected measurement, noise not applied: divide
/// by sigma^2 for the information). `columns.clone[k]` is where the clone of
/// observation k (its block H_k, rows 2k and 2k+1 of fj.H_x, error [dtheta; dp]) sits in
/// Lambda and g. Only the blocks with row offset >= column offset are
/// written (diagonal blocks in full): read Lambda as selfadjointView<Lower>().
/// Throws std::invalid_argument on inconsistent sizes, a
/// column outside Lambda, fewer than 4 rows (2 observations) or more than
/// kMaxFeatureObservations observations.
void addEliminatedFeature(const FeatureJacobian& fj, const FeatureColumns& columns, MatX* Lambda, VecX* g,
                          FeatureEliminationScratch* scratch = nullptr);

/// The projected rows themselves: H_o = N^T H_x (2n - 3 rows, laid out in the
/// columns `columns` of a matrix as wide as H_rows) into H_rows, and r_o = N^T r
/// into r_rows, for an N (an orthonormal basis of the left nullspace of H_f)
/// that gives the same H_o^T H_o and H_o^T r_o as addEliminatedFeature.
/// H_rows must be (2n - 3) x width with every column in range; it is
/// overwritten. For the Kalman form of the MSCKF update when the stacked rows
/// are fewer than the clone columns (docs/msckf_update.md "Two forms").
/// Throws std::invalid_argument as addEliminatedFeature, or on a wrong shape.
void projectedRowsInto(const FeatureJacobian& fj, const FeatureColumns& columns, Eigen::Ref<MatX> H_rows,
                       Eigen::Ref<VecX> r_rows, FeatureEliminationScratch* scratch = nullptr);

/// The covariance of the feature's residual before elimination,
/// C = H_x P_f H_x^T + sigma^2 I (2n x 2n), with P_f the covariance of its
/// clones read from `P_clones` at `columns` (as in addEliminatedFeature) and
/// `variance` = sigma^2 [normalized units^2]. Uses that H_x is block diagonal:
/// C_kl = H_k P_kl H_l^T, lower blocks computed, upper mirrored.
MatX featureResidualCovariance(const FeatureJacobian& fj, const MatX& P_clones, const FeatureColumns& columns,
                               double variance);
/// The same into C, 2n x 2n already (e.g. a MatrixBuffer view).
void featureResidualCovarianceInto(const FeatureJacobian& fj, const MatX& P_clones, const FeatureColumns& columns,
                                   double variance, Eigen::Ref<MatX> C);

/// The chi-square gate statistic of the projected measurement,
/// r_o^T (N^T C N)^-1 r_o with r_o = N^T r (dof = rows - 3), from the
/// unprojected r, C and H_f without forming N: it equals
/// min_y (r - H_f y)^T C^-1 (r - H_f y) (docs/msckf_update.md "Chi-square
/// gate"), computed stably as the last diagonal entry of the QR factor of
/// L^-1 [H_f r] (C = L L^T). Returns false (d2 untouched) when C is not
/// positive definite. Throws std::invalid_argument on inconsistent sizes or
/// fewer than 4 rows.
bool projectedMahalanobisSquared(const MatX& C, const Eigen::Ref<const MatX>& H_f, const Eigen::Ref<const VecX>& r,
                                 double* d2);
/// The same with C factorized in place (its content is lost): no allocation
/// (the whitened [H_f r] is on the stack).
bool projectedMahalanobisSquaredInPlace(Eigen::Ref<MatX> C, const Eigen::Ref<const MatX>& H_f,
                                        const Eigen::Ref<const VecX>& r, double* d2);

}  // namespace skidvio
