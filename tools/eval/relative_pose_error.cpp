#include "tools/eval/relative_pose_error.h"

#include <cmath>
#include <stdexcept>

namespace skidvio {

RelativePoseError relativePoseError(const AssociatedPoses& poses, const std::vector<double>& lengths_m,
                                    int start_step) {
  if (start_step < 1) throw std::invalid_argument("relativePoseError: start_step must be >= 1");
  const std::size_t n = poses.gt.size();
  // Cumulative path distance along the truth.
  std::vector<double> distance(n, 0.0);
  for (std::size_t i = 1; i < n; ++i) distance[i] = distance[i - 1] + (poses.gt[i].p - poses.gt[i - 1].p).norm();

  RelativePoseError rpe;
  double sum_percent = 0.0, sum_deg_per_m = 0.0;
  for (double length : lengths_m) {
    if (!(length > 0.0)) throw std::invalid_argument("relativePoseError: segment lengths must be > 0");
    std::vector<double> percent, deg_per_m, metres, degrees;
    std::size_t j = 0;
    for (std::size_t i = 0; i < n; i += static_cast<std::size_t>(start_step)) {
      if (j <= i) j = i + 1;
      while (j < n && distance[j] - distance[i] < length) ++j;  // distance is non-decreasing in j
      if (j >= n) break;  // no later start has a segment this long either
      const Pose d_est = poses.est[i].inverse() * poses.est[j];
      const Pose d_gt = poses.gt[i].inverse() * poses.gt[j];
      const Pose E = d_est.inverse() * d_gt;
      const double t_err = E.p.norm();
      const double r_err_deg = Log(E.R).norm() * 180.0 / M_PI;
      metres.push_back(t_err);
      degrees.push_back(r_err_deg);
      percent.push_back(100.0 * t_err / length);
      deg_per_m.push_back(r_err_deg / length);
      sum_percent += percent.back();
      sum_deg_per_m += deg_per_m.back();
    }
    RpeSegments s;
    s.length_m = length;
    s.translation_percent = errorStatistics(percent);
    s.rotation_deg_per_m = errorStatistics(deg_per_m);
    s.translation_m = errorStatistics(metres);
    s.rotation_deg = errorStatistics(degrees);
    rpe.segment_count += s.translation_m.count;
    rpe.lengths.push_back(s);
  }
  if (rpe.segment_count > 0) {
    rpe.translation_percent_mean = sum_percent / rpe.segment_count;
    rpe.rotation_deg_per_m_mean = sum_deg_per_m / rpe.segment_count;
  }
  return rpe;
}

}  // namespace skidvio
