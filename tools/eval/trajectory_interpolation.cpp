#include "tools/eval/trajectory_interpolation.h"

#include <algorithm>

namespace skidvio {
namespace {

/// Index k with t_k <= t_ns <= t_{k+1} and the fraction s in [0, 1], or false.
bool bracket(const std::vector<StampedPose>& trajectory, TimeNs t_ns, double max_gap_s, std::size_t& k, double& s) {
  if (trajectory.empty() || t_ns < trajectory.front().t_ns || t_ns > trajectory.back().t_ns) return false;
  const auto after = std::upper_bound(trajectory.begin(), trajectory.end(), t_ns,
                                      [](TimeNs t, const StampedPose& p) { return t < p.t_ns; });
  k = static_cast<std::size_t>(after - trajectory.begin()) - 1;  // t_k <= t_ns
  if (trajectory[k].t_ns == t_ns || k + 1 == trajectory.size()) {
    s = 0.0;
    return true;
  }
  const TimeNs gap = trajectory[k + 1].t_ns - trajectory[k].t_ns;
  if (toSeconds(gap) > max_gap_s) return false;
  s = static_cast<double>(t_ns - trajectory[k].t_ns) / static_cast<double>(gap);
  return true;
}

}  // namespace

std::optional<Pose> interpolatePose(const std::vector<StampedPose>& trajectory, TimeNs t_ns, double max_gap_s) {
  std::size_t k = 0;
  double s = 0.0;
  if (!bracket(trajectory, t_ns, max_gap_s, k, s)) return std::nullopt;
  if (s == 0.0) return trajectory[k].T;
  const Pose& a = trajectory[k].T;
  const Pose& b = trajectory[k + 1].T;
  return Pose(Mat3(a.R * Exp(s * Log(Mat3(a.R.transpose() * b.R)))), Vec3(a.p + s * (b.p - a.p)));
}

std::optional<Vec3> interpolatePosition(const std::vector<StampedPose>& trajectory, TimeNs t_ns, double max_gap_s) {
  std::size_t k = 0;
  double s = 0.0;
  if (!bracket(trajectory, t_ns, max_gap_s, k, s)) return std::nullopt;
  if (s == 0.0) return trajectory[k].T.p;
  return Vec3(trajectory[k].T.p + s * (trajectory[k + 1].T.p - trajectory[k].T.p));
}

}  // namespace skidvio
