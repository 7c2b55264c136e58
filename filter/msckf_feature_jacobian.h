#pragma once
/// Residual and Jacobians of one triangulated feature seen by several clones:
/// the per-feature part of the MSCKF update (DESIGN.md section 8; the model is
/// written out in docs/msckf_update.md).
///
/// Measurement model, per observation of the feature in clone k:
///   p_I_f = R_G_Ik^T (p_G_f - p_G_Ik),  p_C_f = R_C_I p_I_f + p_C_I  (T_C_I = T_I_C^-1),
///   h_k   = (p_C_f.x / p_C_f.z, p_C_f.y / p_C_f.z)   (undistorted normalized coordinates),
///   r_k   = z_k - h_k(x_hat)  ~=  H_clone_k dx_k + H_f_k dp_G_f + n_k,
/// with the clone error dx_k = [dtheta; dp] (R = R_hat Exp(dtheta), p = p_hat + dp).
#include <vector>

#include "core/pose.h"
#include "filter/ground_feature.h"
#include "filter/triangulation.h"

namespace skidvio {

using Mat26 = Eigen::Matrix<double, 2, 6>;

/// Normalized image coordinates of p_G_f [m, in G] in the camera of the clone
/// T_G_I, with the camera extrinsics T_I_C. Jacobians (optional):
///   d_xy_d_clone (2x6) w.r.t. the clone error [dtheta; dp],
///     = d_xy_d_pC R_C_I [skew(p_I_f), -R_G_I^T];
///   d_xy_d_p_G_f (2x3) w.r.t. an additive error of p_G_f,
///     = d_xy_d_pC R_C_I R_G_I^T;
/// where d_xy_d_pC = 1/z [1 0 -x/z; 0 1 -y/z]. depth (optional) receives p_C_f.z [m].
Vec2 projectIntoClone(const Pose& T_G_I, const Pose& T_I_C, const Vec3& p_G_f, Mat26* d_xy_d_clone = nullptr,
                      Mat23* d_xy_d_p_G_f = nullptr, double* depth = nullptr);

/// Most observations of one track: the longest window (filter.max_clones <=
/// 100) plus the new clone.
constexpr int kMaxFeatureObservations = 101;

/// Most rows of one feature's measurement: two per observation and a ground row.
constexpr int kMaxFeatureRows = 2 * kMaxFeatureObservations + 1;

/// 2n (+ 1) rows, n <= kMaxFeatureObservations: storage of a fixed largest size, so
/// that a track of any length needs no heap (issue 21).
template <int Cols>
using FeatureRows = Eigen::Matrix<double, Eigen::Dynamic, Cols, Eigen::ColMajor, kMaxFeatureRows, Cols>;

/// Stacked residual and Jacobians of one feature (n observations, one per clone).
/// With a ground row (ground_feature.h, appendGroundRow) r and H_f have one
/// row more, row 2n, whose clone part is ground_H_x on the clone of
/// observation ground_observation; the row is whitened to the bearings' noise.
struct FeatureJacobian {
  FeatureRows<1> r;    ///< 2n (+ 1): r.segment<2>(2k) = z_k - h_k, normalized units.
  /// 2n x 6, compact: rows 2k, 2k+1 are H_k = d h_k / d [dtheta_k; dp_k]. The
  /// Jacobian w.r.t. all n clones is block diagonal with these blocks (denseHx).
  FeatureRows<kPoseDim> H_x;
  FeatureRows<3> H_f;  ///< 2n (+ 1) x 3: d h / d p_G_f.
  int ground_observation = -1;  ///< the ground row's observation; -1: no ground row
  Mat16 ground_H_x = Mat16::Zero();
  /// The ground row's Jacobian w.r.t. the ground offset z_O_ground (used
  /// where the layout has its column: FeatureColumns::ground_offset).
  double ground_H_offset = 0.0;

  int observations() const { return static_cast<int>(H_x.rows() / 2); }
  bool hasGroundRow() const { return ground_observation >= 0; }
  /// The (2n (+ 1)) x 6n Jacobian w.r.t. the n clones' errors: block
  /// diagonal, and the ground row (without its ground offset column).
  MatX denseHx() const;
};

/// Appends `row` as the ground row of fj (2n rows before; throws
/// std::invalid_argument if fj has one already or the observation is out of range).
void appendGroundRow(const GroundRow& row, FeatureJacobian* fj);
/// Removes fj's ground row, if any.
void removeGroundRow(FeatureJacobian* fj);

/// Fills `out` for the feature p_G_f observed in `observations` (clone order =
/// column-block order of H_x). The residual uses the observations' clone poses;
/// the Jacobians use T_G_I_fej (first estimates, FEJ) when given, else the same
/// poses. H_x and H_f are evaluated at the same poses, so the left nullspace of
/// H_f is consistent with H_x. Returns false (out unchanged) when the feature is
/// not in front of some camera (depth <= 0) at the residual or FEJ poses.
/// Throws std::invalid_argument when T_G_I_fej has the wrong size, there is no
/// observation or more than kMaxFeatureObservations.
bool computeFeatureJacobian(const std::vector<CloneObservation>& observations, const Pose& T_I_C,
                            const Vec3& p_G_f, FeatureJacobian* out,
                            const std::vector<Pose>* T_G_I_fej = nullptr);

}  // namespace skidvio
