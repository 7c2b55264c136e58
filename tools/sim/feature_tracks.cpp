#include "tools/sim/feature_tracks.h"

#include <algorithm>
#include <cmath>

namespace skidvio::sim {

FeatureTrackSimulator::FeatureTrackSimulator(const CameraSimOptions& options, const CameraModel& camera,
                                             const LandmarkWorld& world, bool noise, double pixel_sigma_px,
                                             std::uint64_t seed)
    : o_(options), camera_(camera), world_(world), noise_(noise), sigma_(pixel_sigma_px), rng_(seed) {}

FeatureFrame FeatureTrackSimulator::observe(TimeNs t_ns, const Pose& T_G_C, std::vector<ObservationTruth>* truth) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> n01(0.0, 1.0);
  const Pose T_C_G = T_G_C.inverse();
  const double radius = std::hypot(o_.max_depth_m, o_.max_depth_m);  // covers the frustum's corners
  // Visible landmarks and their exact pixels.
  struct Visible {
    int landmark;
    Vec2 uv;
  };
  std::vector<Visible> visible;
  for (int idx : world_.near(T_G_C.p, std::min(radius, 1.5 * o_.max_depth_m))) {
    const Vec3 p_C = T_C_G * world_.landmarks()[idx];
    if (p_C.z() < o_.min_depth_m || p_C.z() > o_.max_depth_m) continue;
    const auto uv = camera_.project(p_C);
    if (!uv || !camera_.inImage(*uv, o_.border_px)) continue;
    visible.push_back({idx, *uv});
  }
  // Continue the tracks of the last frame (unless they break), then start new ones.
  std::unordered_map<int, std::int64_t> next_active;
  std::vector<std::pair<std::int64_t, Visible>> chosen;
  std::vector<Visible> fresh;
  for (const Visible& v : visible) {
    const auto it = active_.find(v.landmark);
    const bool breaks = unit(rng_) < o_.track_break_probability;
    if (it != active_.end() && !breaks) {
      chosen.push_back({it->second, v});
    } else if (it == active_.end()) {
      fresh.push_back(v);
    }
  }
  if (static_cast<int>(chosen.size()) > o_.max_features) chosen.resize(static_cast<std::size_t>(o_.max_features));
  // A random pick among the untracked visible landmarks (Fisher-Yates with our rng).
  for (std::size_t i = 0; i + 1 < fresh.size(); ++i) {
    const std::size_t j = i + static_cast<std::size_t>(unit(rng_) * static_cast<double>(fresh.size() - i));
    std::swap(fresh[i], fresh[std::min(j, fresh.size() - 1)]);
  }
  for (const Visible& v : fresh) {
    if (static_cast<int>(chosen.size()) >= o_.max_features) break;
    chosen.push_back({next_id_++, v});
  }
  std::sort(chosen.begin(), chosen.end(), [](const auto& a, const auto& b) { return a.first < b.first; });

  FeatureFrame frame;
  frame.t_ns = t_ns;
  if (truth) truth->clear();
  for (const auto& [id, v] : chosen) {
    next_active[v.landmark] = id;
    Vec2 uv = v.uv;
    bool outlier = false;
    if (noise_) {
      // Named steps, second argument first: argument order is unspecified
      // (simulator.cpp, gauss3); this is the order g++ took on x86-64.
      const double dv = n01(rng_), du = n01(rng_);
      uv += sigma_ * Vec2(du, dv);
      if (unit(rng_) < o_.outlier_fraction) {
        const double angle = 2.0 * M_PI * unit(rng_);
        const double size = o_.outlier_min_px + (o_.outlier_max_px - o_.outlier_min_px) * unit(rng_);
        uv += size * Vec2(std::cos(angle), std::sin(angle));
        outlier = true;
      }
      if (!camera_.inImage(uv)) continue;  // pushed out of the image: lost this frame
    }
    frame.features.push_back({id, uv});
    if (truth) truth->push_back({id, v.landmark, v.uv, outlier});
  }
  active_ = std::move(next_active);
  return frame;
}

}  // namespace skidvio::sim
