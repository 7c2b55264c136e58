#pragma once
/// The IMU preintegration factor between keyframes i and j (Forster et al.
/// 2017, eq. 45, with the first-order bias correction of eq. 44; docs/ba.md
/// "IMU factor"). Residual in ImuErr order, whitened by the preintegration's
/// sqrt information:
///   dR_c = dR Exp(J_R,bg db_g),  db = b_i - b_lin
///   r_theta = Log(dR_c^T R_i^T R_j)
///   r_p     = R_i^T (p_j - p_i - v_i dt - g dt^2/2) - (dp + J_p,bg db_g + J_p,ba db_a)
///   r_v     = R_i^T (v_j - v_i - g dt) - (dv + J_v,bg db_g + J_v,ba db_a)
///   r_bg = b_g,j - b_g,i,  r_ba = b_a,j - b_a,i   (the bias random walk)
/// Parameters: pose_i, speed_bias_i, pose_j, speed_bias_j.
#include <ceres/sized_cost_function.h>

#include "tools/ba/imu_preintegration.h"

namespace skidvio::ba {

using Mat15x6 = Eigen::Matrix<double, 15, 6>;
using Mat15x9 = Eigen::Matrix<double, 15, 9>;

/// Tangent Jacobians of the unwhitened residual: poses in [dtheta; dp],
/// speed_bias in [v, b_g, b_a].
struct ImuResidualJacobians {
  Mat15x6 d_pose_i = Mat15x6::Zero(), d_pose_j = Mat15x6::Zero();
  Mat15x9 d_speed_bias_i = Mat15x9::Zero(), d_speed_bias_j = Mat15x9::Zero();
};

/// The unwhitened residual at the IMU states x_i, x_j; g_G gravity in G.
Vec15 imuResidual(const ImuPreintegration& pre, const ImuState& x_i, const ImuState& x_j, const Vec3& g_G,
                  ImuResidualJacobians* jacobians = nullptr);

class ImuFactor : public ceres::SizedCostFunction<15, 7, 9, 7, 9> {
 public:
  ImuFactor(ImuPreintegration pre, const Vec3& g_G) : pre_(std::move(pre)), g_G_(g_G) {}
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;
  const ImuPreintegration& preintegration() const { return pre_; }

 private:
  ImuPreintegration pre_;
  Vec3 g_G_;
};

}  // namespace skidvio::ba
