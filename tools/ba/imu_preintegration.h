#pragma once
/// IMU preintegration between two keyframes (Forster et al. 2017, "On-manifold
/// preintegration", eqs. 26-44; docs/ba.md "IMU factor").
///
/// The increments are the IMU's motion in the frame of keyframe i, without
/// gravity, at the linearization biases b_lin:
///   dR = R_i^T R_j,  dv = R_i^T (v_j - v_i - g dt),  dp = R_i^T (p_j - p_i - v_i dt - g dt^2 / 2).
/// They are the filter's own propagation (filter/imu_propagator.h) started at
/// the identity state (R = I, p = v = 0, biases b_lin): the mean of that
/// propagation is (dR, dp + g dt^2/2, dv + g dt), its transition's bias
/// columns are d(dtheta, dp, dv)/d(b_g, b_a) and its discrete noise the
/// covariance of [dtheta, dp, dv, b_g, b_a] (ImuErr order), so the BA and the
/// filter integrate the IMU with one piece of code.
#include <vector>

#include "core/sensor_data.h"
#include "filter/imu_propagator.h"

namespace skidvio::ba {

struct ImuPreintegration {
  TimeNs t0_ns = 0, t1_ns = 0;
  double dt_s = 0.0;
  Vec3 b_g_lin = Vec3::Zero(), b_a_lin = Vec3::Zero();
  Mat3 dR = Mat3::Identity();
  Vec3 dp = Vec3::Zero(), dv = Vec3::Zero();
  /// d [dtheta; dp; dv] / d [b_g; b_a] at b_lin (rows ImuErr kTheta, kPos, kVel).
  Eigen::Matrix<double, 9, 6> d_delta_d_bias = Eigen::Matrix<double, 9, 6>::Zero();
  /// Covariance of [dtheta, dp, dv, b_g - b_g_i, b_a - b_a_i] (ImuErr order), and S with S^T S = covariance^-1.
  Mat15 covariance = Mat15::Zero();
  Mat15 sqrt_information = Mat15::Identity();
  PropagationReport report;
};

/// Preintegrates the samples over [t0, t1] (interpolated at the ends as the
/// filter does) at the biases b_g, b_a, with the propagator's noise and gravity.
ImuPreintegration preintegrateImu(const ImuPropagator& propagator, const std::vector<ImuSample>& samples,
                                  TimeNs t0_ns, TimeNs t1_ns, const Vec3& b_g, const Vec3& b_a);

}  // namespace skidvio::ba
