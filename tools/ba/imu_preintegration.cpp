#include "tools/ba/imu_preintegration.h"

#include <Eigen/Cholesky>

namespace skidvio::ba {

ImuPreintegration preintegrateImu(const ImuPropagator& propagator, const std::vector<ImuSample>& samples,
                                  TimeNs t0_ns, TimeNs t1_ns, const Vec3& b_g, const Vec3& b_a) {
  ImuState start;
  start.b_g = b_g;
  start.b_a = b_a;
  const ImuPropagation prop = propagator.propagateImu(start, start, samples, t0_ns, t1_ns);
  ImuPreintegration pre;
  pre.t0_ns = t0_ns;
  pre.t1_ns = t1_ns;
  pre.dt_s = toSeconds(t1_ns - t0_ns);
  pre.b_g_lin = b_g;
  pre.b_a_lin = b_a;
  const Vec3& g = propagator.gravity();
  pre.dR = prop.imu.R_G_I;
  pre.dv = prop.imu.v_G_I - g * pre.dt_s;
  pre.dp = prop.imu.p_G_I - 0.5 * g * pre.dt_s * pre.dt_s;
  pre.d_delta_d_bias = prop.Phi.block<9, 6>(ImuErr::kTheta, ImuErr::kBg);
  pre.covariance = 0.5 * (prop.Qd + prop.Qd.transpose());
  // A floor far below any sensor's noise keeps the Cholesky factor finite
  // for an interval of a few samples.
  pre.covariance.diagonal().array() += 1e-16;
  const Eigen::LLT<Mat15> llt(pre.covariance);
  pre.sqrt_information = llt.matrixL().solve(Mat15::Identity());
  pre.report = prop.report;
  return pre;
}

}  // namespace skidvio::ba
