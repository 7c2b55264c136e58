#pragma once
/// Position RMSE against GPS (docs/evaluation.md "GPS RMSE"; the paper's
/// Table "RMSE Test", which interpolates the estimated poses at the GPS
/// stamps): for each GPS sample inside the estimate's time span, the estimate
/// position linearly interpolated at its stamp, aligned to the GPS positions
/// (pos-yaw, SE(3) or none, on these pairs), and the per-axis and norm RMSE.
#include <limits>
#include <vector>

#include "tools/eval/trajectory_metrics.h"

namespace skidvio {

struct GpsError {
  int count = 0;    ///< GPS samples compared
  int skipped = 0;  ///< GPS samples outside the estimate's span (or in a gap longer than max_gap_s)
  Vec3 rmse_xyz = Vec3::Zero();    ///< sqrt(mean(e_x^2)), ... (m)
  double rmse_horizontal = 0.0;    ///< sqrt(mean(e_x^2 + e_y^2)) = |rmse_xyz.head(2)| (the paper's "Norm")
  ErrorStatistics error_m;         ///< statistics of |e| (3D); error_m.rmse = |rmse_xyz|
  Pose T_gps_est;                  ///< alignment applied to the estimate
};

/// e_k = p_gps_k - T (p_est interpolated at t_k), T from alignTrajectory on
/// the interpolated pairs. Both inputs sorted by time.
GpsError gpsError(const std::vector<StampedPose>& estimate, const std::vector<GpsSample>& gps, Alignment alignment,
                  double max_gap_s = std::numeric_limits<double>::infinity());

}  // namespace skidvio
