#include "filter/camera_time_offset.h"

#include <algorithm>
#include <stdexcept>

#include "filter/imu_propagator.h"

namespace skidvio {

Vec6 captureTimeJacobian(const Vec3& w_I, const Vec3& v_G_I) {
  Vec6 J;
  J << w_I, v_G_I;  // R(t + dt) = R Exp(w_I dt), p(t + dt) = p + v_G_I dt
  return J;
}

Vec3 gyroRateAround(const std::vector<ImuSample>& samples, TimeNs t_ns, double window_s) {
  if (samples.empty()) throw std::invalid_argument("gyroRateAround: no samples");
  const TimeNs half = fromSeconds(0.5 * window_s);
  const auto first = std::lower_bound(samples.begin(), samples.end(), t_ns - half,
                                      [](const ImuSample& s, TimeNs t) { return s.t_ns < t; });
  Vec3 sum = Vec3::Zero();
  int n = 0;
  for (auto it = first; it != samples.end() && it->t_ns <= t_ns + half; ++it) {
    sum += it->w_m;
    ++n;
  }
  return window_s > 0.0 && n > 0 ? Vec3(sum / n) : imuSampleAt(samples, t_ns).w_m;
}

bool rateWindowComplete(const std::vector<ImuSample>& samples, TimeNs t_ns, double window_s) {
  return !samples.empty() && samples.back().t_ns >= t_ns + fromSeconds(0.5 * window_s);
}

bool needsKeyTimeColumn(const State& state, const std::vector<StateBlock>& blocks) {
  if (!state.hasCameraTimeOffset()) return false;
  for (const StateBlock& b : blocks) {
    for (const auto& kv : state.clones()) {
      const Clone& c = kv.second;
      if (c.offset == b.offset && b.size == StateLayout::kCloneDim && !c.d_capture_d_time_offset.isZero(0.0))
        return true;
    }
  }
  return false;
}

void fillKeyTimeColumn(const State& state, MatX& H, std::vector<StateBlock>& blocks) {
  auto column = H.col(H.cols() - 1);
  column.setZero();
  int col = 0;
  for (const StateBlock& b : blocks) {
    for (const auto& kv : state.clones()) {
      const Clone& c = kv.second;
      if (c.offset != b.offset || b.size != StateLayout::kCloneDim || c.d_capture_d_time_offset.isZero(0.0)) continue;
      column.noalias() -= H.middleCols<StateLayout::kCloneDim>(col) * c.d_capture_d_time_offset;
    }
    col += b.size;
  }
  blocks.push_back(state.cameraTimeOffsetBlock());
}

void addKeyTimeColumn(const State& state, MatX& H, std::vector<StateBlock>& blocks) {
  if (!needsKeyTimeColumn(state, blocks)) return;
  H.conservativeResize(Eigen::NoChange, H.cols() + 1);
  fillKeyTimeColumn(state, H, blocks);
}

}  // namespace skidvio
