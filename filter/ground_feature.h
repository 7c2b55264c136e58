#pragma once
/// Ground features: a metric scale that needs no accelerometer
/// (docs/msckf_update.md "Ground features").
///
/// A monocular camera sees the path up to scale, and a noisy accelerometer
/// hardly sees the scale either (docs/robots.md, sessions 13-16); but the
/// camera's height above the ground is known (T_I_O, T_I_C). A feature that
/// lies on the ground near the robot is at height 0 in the odometer frame O
/// of a nearby clone (O sits on the ground, its z axis along the ground
/// normal; DESIGN.md section 1):
///
///   h = e3^T R_G_O^T (p_G_f - p_G_O),  R_G_O = R_G_I R_I_O,  p_G_O = p_G_I + R_G_I p_I_O,
///
/// a pseudo-measurement z = 0 with noise sigma_h(d) growing with the
/// horizontal distance d from O (the ground between robot and feature is not
/// the robot's plane: its tilt and curvature). The MSCKF stacks this row with
/// the feature's bearings before it eliminates the feature, so the row adds
/// one degree of freedom: how high the triangulated point sits, which is the
/// path's scale times the camera's height.
///
/// The ground the camera sees may lie off O's plane by a few centimetres (a
/// T_I_O measured to the wheel axle, tyres that sink, grass). With the
/// ground offset z_O_ground in the state (filter.msckf.ground_features.
/// estimate_offset) the row is h - z_O_ground = 0: the rows then hold the
/// scale constant along the run and share one unknown height, instead of
/// taking the calibration as exact (docs/msckf_update.md "Ground offset").
#include <vector>

#include "core/pose.h"
#include "core/types.h"
#include "filter/triangulation.h"

namespace skidvio {

using Mat16 = Eigen::Matrix<double, 1, 6>;
using Mat13 = Eigen::Matrix<double, 1, 3>;

struct GroundFeatureOptions {
  /// On by default: on 20 drawn robots (paper-loop seeds 601-620, used to
  /// choose the values below) ATE 2.42 -> 0.98 m, final drift 0.63 -> 0.41 %
  /// (docs/msckf_update.md "Ground features"). Config key
  /// `filter.msckf.ground_features.enabled`.
  bool enabled = true;
  /// A triangulated feature is taken for a ground point when its height in
  /// the nearest clone's O is within this (m). It must cover the height error
  /// of a path whose scale is a few percent off (camera height x scale
  /// error), and stay below the lowest object points (0.1-0.2 m).
  double max_height_m = 0.06;
  /// Only features this close to the nearest clone's O horizontally (m).
  /// Farther ground points are well triangulated too, but the robot's plane
  /// is a worse model of the ground there (sigma_h below).
  double max_distance_m = 15.0;
  /// sigma_h(d)^2 = sigma_m^2 + (sigma_slope d)^2 + (sigma_curvature d^2 / 2)^2:
  /// ground roughness (m), the ground's tilt against the robot's (rad), its
  /// curvature (1/m). A tighter terrain (0.002, 0.0005) lowered the drawn
  /// robots' drift a little further but put fewer alphas inside 3 sigma on
  /// `hills`; 4x the curvature (0.01, 0.01, 4 m) gave less.
  double sigma_m = 0.02;
  double sigma_slope = 0.005;
  double sigma_curvature = 0.002;
  /// Estimate the ground's height in O, z_O_ground, as a state (a random
  /// walk from 0 with sigma offset_sigma_m), instead of taking T_I_O's
  /// ground as exact. Off by default: it repairs a T_I_O 2 cm off in height
  /// on the built-in robot (ATE 1.48 -> 0.79 m), but with a noisy IMU the
  /// rest of the filter's scale is biased and moves the offset instead of
  /// being corrected by it (drawn robots, IMUs >= 10x: ATE 1.47 -> 3.95 m;
  /// docs/msckf_update.md "Ground offset"). Config keys
  /// `filter.msckf.ground_features.{estimate_offset, offset_sigma_m,
  /// offset_walk_m_per_sqrt_s}`.
  bool estimate_offset = false;
  double offset_sigma_m = 0.005;
  double offset_walk_m_per_sqrt_s = 2e-4;
};

/// The camera's height over the ground plane of the odometer frame O (the
/// z of p_O_C, from T_I_O and T_I_C), m: the height the rows take as exact.
double cameraOverGround(const Pose& T_I_O, const Pose& T_I_C);
/// Below this the calibration cannot be a ground robot's camera (a T_I_O
/// with O above the camera, a sign error): the estimator turns the rows off
/// and says so.
constexpr double kMinCameraOverGroundM = 0.05;
/// Whether the rows are used: enabled, and the camera at least
/// kMinCameraOverGroundM over the ground plane (the estimator and the run
/// report ask the same).
bool groundRowsApply(const GroundFeatureOptions& options, const Pose& T_I_O, const Pose& T_I_C);

/// h = e3^T R_G_O^T (p_G_f - p_G_O) of the clone T_G_I (m), with optional
/// Jacobians w.r.t. the clone error [dtheta; dp] (R = R_hat Exp(dtheta),
/// p = p_hat + dp) and an additive error of p_G_f:
///   d h / d clone = e3^T R_I_O^T [skew(p_I_f), -R_G_I^T],  d h / d p_G_f = e3^T R_I_O^T R_G_I^T,
/// with p_I_f = R_G_I^T (p_G_f - p_G_I). horizontal_m (optional) receives the
/// distance of the feature from O's origin within O's xy plane.
double groundHeight(const Pose& T_G_I, const Pose& T_I_O, const Vec3& p_G_f, Mat16* d_h_d_clone = nullptr,
                    Mat13* d_h_d_p_G_f = nullptr, double* horizontal_m = nullptr);

/// sigma_h(d) of GroundFeatureOptions (m).
double groundHeightSigma(const GroundFeatureOptions& options, double horizontal_m);

/// One ground row, whitened: multiplied by `weight` = the bearings' sigma
/// over sigma_h, so that it has the bearings' noise.
struct GroundRow {
  int observation = -1;  ///< index of the clone's observation the row belongs to
  double r = 0.0;        ///< weight (0 - (h - z_O_ground)), at the residual poses
  Mat16 H_x = Mat16::Zero();  ///< weight d h / d clone, at the Jacobian poses
  Mat13 H_f = Mat13::Zero();  ///< weight d h / d p_G_f
  double H_offset = 0.0;      ///< weight d (h - z_O_ground) / d z_O_ground = -weight
  double height_m = 0.0;      ///< h, unweighted
  double sigma_m = 0.0;       ///< sigma_h
};

/// The ground row of a triangulated feature, or false when it is not a
/// ground point by GroundFeatureOptions (more than max_height_m from the
/// ground at z_O_ground, or too far, at the observation nearest to it
/// horizontally). z_O_ground: the ground's height in O (m), 0 when it is not
/// estimated. `observations` hold the residual
/// poses; `T_G_I_jacobian` (optional, same size) the poses the Jacobians are
/// taken at (first estimates, as for the bearings). `sigma_bearing` is the
/// bearings' noise in normalized units.
bool groundRow(const std::vector<CloneObservation>& observations, const std::vector<Pose>* T_G_I_jacobian,
               const Pose& T_I_O, double z_O_ground, const Vec3& p_G_f, const GroundFeatureOptions& options, double sigma_bearing,
               GroundRow* out);

}  // namespace skidvio
