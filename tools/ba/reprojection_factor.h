#pragma once
/// The reprojection factor of a landmark in inverse depth anchored in its
/// host keyframe h, observed in keyframe j (docs/ba.md "Reprojection";
/// the parameterization of Civera et al. 2008 reduced to one depth, as in
/// VINS-Mono and DSO). With the host's undistorted normalized observation
/// (x_h, y_h) held fixed and rho = 1/depth in the host camera:
///   p_Ch = [x_h, y_h, 1] / rho,   p_G = T_G_Ih T_I_C p_Ch,
///   p_Cj = (T_G_Ij T_I_C)^-1 p_G,   r = (p_Cj.xy / p_Cj.z - [x_j, y_j]) / sigma
/// with sigma the pixel noise over the focal length. A robust loss goes with
/// it in the problem (ba.reprojection_loss).
/// Parameters: pose_h, pose_j, rho.
#include <ceres/sized_cost_function.h>

#include "core/pose.h"

namespace skidvio::ba {

/// The whitened residual of the point p_Ch (host camera) seen in target j,
/// with its Jacobians (each optional) w.r.t. the host and target pose tangents
/// and p_Ch: the math both landmark parameterizations share.
Vec2 anchoredReprojection(const Pose& T_G_Ih, const Pose& T_G_Ij, const Pose& T_I_C, const Vec3& p_Ch,
                          const Vec2& xy_target, double inv_sigma, Eigen::Matrix<double, 2, 6>* d_host,
                          Eigen::Matrix<double, 2, 6>* d_target, Mat23* d_p_Ch);

class ReprojectionFactor : public ceres::SizedCostFunction<2, 7, 7, 1> {
 public:
  ReprojectionFactor(const Vec2& xy_host, const Vec2& xy_target, const Pose& T_I_C, double sigma_normalized);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;
  /// Depth of the point in the target camera at these parameters (m; <= 0: behind it).
  double targetDepth(const double* pose_h, const double* pose_j, double rho) const;

 private:
  Vec3 bearing_host_;  ///< [x_h, y_h, 1]
  Vec2 xy_target_;
  Pose T_I_C_;
  double inv_sigma_;
};

/// The same with the host bearing estimated too (`ba.landmark_bearing`): the
/// landmark is [alpha, beta, rho], p_Ch = [alpha, beta, 1] / rho (Civera et
/// al. 2008's anchored inverse depth), and the host's own observation is a
/// HostBearingFactor, so its pixel noise is modelled instead of taken as zero.
/// Parameters: pose_h, pose_j, [alpha, beta, rho].
class BearingReprojectionFactor : public ceres::SizedCostFunction<2, 7, 7, 3> {
 public:
  BearingReprojectionFactor(const Vec2& xy_target, const Pose& T_I_C, double sigma_normalized);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;
  /// Depth of the point in the target camera (m; <= 0: behind it).
  double targetDepth(const double* pose_h, const double* pose_j, const double* abr) const;

 private:
  Vec2 xy_target_;
  Pose T_I_C_;
  double inv_sigma_;
};

/// The host's observation of a [alpha, beta, rho] landmark: r = ([alpha, beta] - xy_h) / sigma.
class HostBearingFactor : public ceres::SizedCostFunction<2, 3> {
 public:
  HostBearingFactor(const Vec2& xy_host, double sigma_normalized) : xy_host_(xy_host), inv_sigma_(1.0 / sigma_normalized) {}
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  Vec2 xy_host_;
  double inv_sigma_;
};

}  // namespace skidvio::ba
