#include "tools/eval/gps_error.h"

#include <cmath>

#include "tools/eval/trajectory_interpolation.h"

namespace skidvio {

GpsError gpsError(const std::vector<StampedPose>& estimate, const std::vector<GpsSample>& gps, Alignment alignment,
                  double max_gap_s) {
  GpsError out;
  // Positions only: alignTrajectory reads only .p of the pairs.
  AssociatedPoses pairs;
  for (const GpsSample& g : gps) {
    const std::optional<Vec3> p_est = interpolatePosition(estimate, g.t_ns, max_gap_s);
    if (!p_est) {
      ++out.skipped;
      continue;
    }
    pairs.t_ns.push_back(g.t_ns);
    pairs.est.emplace_back(Mat3::Identity(), *p_est);
    pairs.gt.emplace_back(Mat3::Identity(), g.p_G);
  }
  out.count = static_cast<int>(pairs.t_ns.size());
  if (out.count == 0) return out;
  out.T_gps_est = alignTrajectory(pairs, alignment);
  Vec3 sum_sq = Vec3::Zero();
  std::vector<double> norms;
  for (int k = 0; k < out.count; ++k) {
    const Vec3 e = pairs.gt[k].p - out.T_gps_est * pairs.est[k].p;
    sum_sq += e.cwiseProduct(e);
    norms.push_back(e.norm());
  }
  out.rmse_xyz = (sum_sq / out.count).cwiseSqrt();
  out.rmse_horizontal = out.rmse_xyz.head<2>().norm();
  out.error_m = errorStatistics(norms);
  return out;
}

}  // namespace skidvio
