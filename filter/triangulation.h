#pragma once
/// Triangulation of one feature from its observations in several clones
/// (DESIGN.md section 8; derivation and rejection rules: docs/msckf_update.md).
///
/// Pipeline (after OpenVINS FeatureInitializer): linear triangulation in an
/// anchor camera frame A, then Levenberg-Marquardt on the reprojection error in
/// the inverse-depth parameterization [alpha, beta, rho] = [x/z, y/z, 1/z] of
/// p_A_f, then quality checks. Observations are undistorted normalized image
/// coordinates (x, y) = (X/Z, Y/Z) of the point in the camera frame C.
#include <vector>

#include "core/pose.h"

namespace skidvio {

/// One observation of a feature: the pose of the clone that saw it and the
/// undistorted normalized image coordinates of the feature in that clone's camera.
struct CloneObservation {
  Pose T_G_I;     ///< IMU pose of the clone, G <- I.
  Vec2 xy;        ///< Normalized image coordinates (X/Z, Y/Z) in C, unitless.
};

/// Why a triangulation was rejected (kOk when it was not).
enum class TriangulationStatus {
  kOk,
  kTooFewObservations,      ///< Fewer than 2 observations.
  kNotFinite,               ///< NaN/inf in the input or in the solution.
  kIllConditioned,          ///< Too little parallax: linear system condition number too large.
  kBehindCamera,            ///< Non-positive depth in some view.
  kTooClose,                ///< Depth below min_depth in some view.
  kTooFar,                  ///< Depth above max_depth in some view.
  kInsufficientBaseline,    ///< Anchor distance / largest baseline above max_depth_to_baseline.
  kNotConverged,            ///< Gauss-Newton hit max_iterations without converging.
  kLargeReprojectionError,  ///< Some reprojection error above max_reprojection_error.
};

/// A short English name of the status, for logs and test messages.
const char* toString(TriangulationStatus status);

/// Thresholds of the triangulation and its checks. Defaults follow OpenVINS
/// (FeatureInitializerOptions) where it has the same check.
struct TriangulationOptions {
  /// Largest allowed sigma_max / sigma_min of the 3x3 linear system (parallax check).
  double max_condition_number = 10000.0;
  /// Allowed depth range in every view [m].
  double min_depth = 0.1;
  double max_depth = 60.0;
  /// Largest allowed |p_A_f| / (largest camera-centre distance from the anchor).
  double max_depth_to_baseline = 40.0;
  /// Largest allowed reprojection error of any observation after refinement,
  /// as the norm of the 2D error in normalized coordinates (pixels / focal length).
  double max_reprojection_error = 0.02;
  /// Levenberg-Marquardt: number of linear solves, initial and largest damping.
  int max_iterations = 20;
  double initial_lambda = 1e-3;
  double max_lambda = 1e10;
  /// Converged when |dx| <= step_tolerance * (|x| + step_tolerance), x = [alpha, beta, rho].
  double step_tolerance = 1e-10;
  /// Converged when the relative cost decrease of an accepted step is below this.
  double cost_tolerance = 1e-14;
};

/// The outcome of a triangulation. p_G_f and p_A_f are the last estimate even
/// when the status is a rejection (useful for diagnostics), but must not be used then.
struct TriangulationResult {
  TriangulationStatus status = TriangulationStatus::kTooFewObservations;
  Vec3 p_G_f = Vec3::Zero();      ///< Feature in G [m].
  Vec3 p_A_f = Vec3::Zero();      ///< Feature in the anchor camera frame [m].
  int anchor_index = 0;           ///< Index of the anchor observation.
  double condition_number = 0.0;  ///< Of the linear system (sigma_max / sigma_min).
  int iterations = 0;             ///< Linear solves done by the refinement.
  double max_reprojection_error = 0.0;  ///< Largest |z - h| over the views, normalized units.

  bool ok() const { return status == TriangulationStatus::kOk; }
};

/// Work vectors of triangulateFeature and refineInverseDepth, kept by a
/// caller that triangulates every keyframe so that they do not allocate.
struct TriangulationScratch {
  std::vector<Pose> T_G_C;  ///< camera poses of the observations
  std::vector<Pose> T_C_A;  ///< the same relative to the anchor camera
  std::vector<Vec2> xy;
};

/// Camera poses T_G_C = T_G_I * T_I_C of the observing clones.
std::vector<Pose> cameraPoses(const std::vector<CloneObservation>& observations, const Pose& T_I_C);

/// Linear triangulation in the anchor camera frame A (OpenVINS
/// single_triangulation): with b_i the unit bearing of view i rotated into A
/// and c_i its camera centre in A, solves sum(I - b_i b_i^T) p = sum(I - b_i b_i^T) c_i,
/// the point closest to all rays in the least-squares sense.
/// Checks only: observation count, finiteness, condition number, anchor depth
/// (behind / too close / too far). T_G_C: camera poses, xy: normalized coordinates.
/// Throws std::invalid_argument when the sizes differ or anchor_index is out of range.
TriangulationResult triangulateLinear(const std::vector<Pose>& T_G_C, const std::vector<Vec2>& xy,
                                      int anchor_index, const TriangulationOptions& options);

/// Projection of an anchored inverse-depth point into camera Ci:
/// h = R_Ci_A [alpha; beta; 1] + rho p_Ci_A (= rho * p_Ci_f), returns (h_x/h_z, h_y/h_z).
/// d_xy_d_abr (optional) is the 2x3 Jacobian w.r.t. [alpha, beta, rho].
/// h_z (optional) receives rho times the depth of the point in Ci.
Vec2 projectInverseDepth(const Pose& T_Ci_A, const Vec3& alpha_beta_rho, Mat23* d_xy_d_abr = nullptr,
                         double* h_z = nullptr);

/// Levenberg-Marquardt refinement of p_A_f (the anchor camera frame A =
/// T_G_C[anchor_index]) minimizing sum |xy_i - projectInverseDepth(T_Ci_A, x)|^2
/// over x = [alpha, beta, rho]. Starts from p_A_f_init (which must have z > 0).
/// Status is kOk or kNotConverged (also kNotFinite/kBehindCamera if the start is
/// unusable); no other check is done here.
TriangulationResult refineInverseDepth(const std::vector<Pose>& T_G_C, const std::vector<Vec2>& xy,
                                       int anchor_index, const Vec3& p_A_f_init,
                                       const TriangulationOptions& options,
                                       TriangulationScratch* scratch = nullptr);

/// The full pipeline: cameraPoses, triangulateLinear, refineInverseDepth, then
/// the checks in every view (depth range, baseline ratio, reprojection error).
/// Returns p_G_f with kOk, or the first reason for rejection.
TriangulationResult triangulateFeature(const std::vector<CloneObservation>& observations, const Pose& T_I_C,
                                       const TriangulationOptions& options = TriangulationOptions(),
                                       int anchor_index = 0,
                                       TriangulationScratch* scratch = nullptr);

}  // namespace skidvio
