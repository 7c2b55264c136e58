#pragma once
/// Synthetic clone windows and features for the MSCKF measurement tests
/// (triangulation, feature Jacobian, nullspace projection, compression).
#include <cmath>
#include <random>
#include <vector>

#include "core/pose.h"
#include "filter/state.h"
#include "filter/triangulation.h"

namespace skidvio::test {

/// Forward-looking camera: C z = I x, C x = -I y, C y = -I z, offset from the IMU.
inline Pose forwardCameraExtrinsics() {
  Mat3 R_I_C;
  R_I_C << 0.0, 0.0, 1.0,
          -1.0, 0.0, 0.0,
           0.0, -1.0, 0.0;
  return Pose(R_I_C, Vec3(0.12, -0.03, 0.05));
}

/// A robot-like window: n clones spaced `spacing` m along a gently curving path
/// with small roll/pitch, yaw changing by a few degrees per clone.
inline std::vector<Pose> cloneWindow(std::mt19937& rng, int n, double spacing) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Pose> T_G_I;
  double yaw = 0.5 * u(rng);
  Vec3 p(u(rng), u(rng), 0.3 + 0.05 * u(rng));
  for (int k = 0; k < n; ++k) {
    const Mat3 R = Exp(Vec3(0.0, 0.0, yaw)) * Exp(Vec3(0.03 * u(rng), 0.03 * u(rng), 0.0));
    T_G_I.emplace_back(R, p);
    p += spacing * Vec3(std::cos(yaw), std::sin(yaw), 0.02 * u(rng));
    yaw += 0.05 * u(rng);
  }
  return T_G_I;
}

/// Whether every camera of the window sees p_G_f: in front, inside a +-40
/// deg field of view.
inline bool visibleInAll(const std::vector<Pose>& T_G_I, const Pose& T_I_C, const Vec3& p_G_f) {
  for (const Pose& T : T_G_I) {
    const Vec3 p_C_f = (T * T_I_C).inverse() * p_G_f;
    if (!(p_C_f.z() > 0.5 && std::abs(p_C_f.x()) < 0.84 * p_C_f.z() && std::abs(p_C_f.y()) < 0.84 * p_C_f.z()))
      return false;
  }
  return true;
}

/// The angle between the rays to p_G_f from the first and the last camera, rad.
inline double parallax(const std::vector<Pose>& T_G_I, const Pose& T_I_C, const Vec3& p_G_f) {
  const Vec3 ray_first = p_G_f - (T_G_I.front() * T_I_C).p;
  const Vec3 ray_last = p_G_f - (T_G_I.back() * T_I_C).p;
  return std::atan2(ray_first.cross(ray_last).norm(), ray_first.dot(ray_last));
}

/// A point seen by every clone of the window, depth in [min_depth, max_depth]
/// from the first camera, inside a +-40 deg field of view of all cameras, and
/// with at least min_parallax [rad] between the rays of the first and last
/// camera (points near the direction of travel have none and cannot be triangulated).
inline Vec3 visiblePoint(std::mt19937& rng, const std::vector<Pose>& T_G_I, const Pose& T_I_C, double min_depth,
                         double max_depth, double min_parallax = 0.03) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_real_distribution<double> depth(min_depth, max_depth);
  const Pose T_G_C0 = T_G_I.front() * T_I_C;
  for (;;) {
    const double z = depth(rng);
    const Vec3 p_G_f = T_G_C0 * Vec3(0.6 * z * u(rng), 0.4 * z * u(rng), z);
    if (visibleInAll(T_G_I, T_I_C, p_G_f) && parallax(T_G_I, T_I_C, p_G_f) >= min_parallax) return p_G_f;
  }
}

/// Exact normalized observations of p_G_f in every clone, plus optional
/// Gaussian noise of sigma (normalized units) on each coordinate.
inline std::vector<CloneObservation> observe(const std::vector<Pose>& T_G_I, const Pose& T_I_C, const Vec3& p_G_f,
                                             std::mt19937* rng = nullptr, double sigma = 0.0) {
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<CloneObservation> obs;
  for (const Pose& T : T_G_I) {
    const Vec3 p_C_f = (T * T_I_C).inverse() * p_G_f;
    Vec2 xy = p_C_f.head<2>() / p_C_f.z();
    if (rng != nullptr && sigma > 0.0) xy += sigma * Vec2(noise(*rng), noise(*rng));
    obs.push_back({T, xy});
  }
  return obs;
}

/// A state with one clone at each pose of T_G_I, 0.2 s apart (IMU prior
/// variance 1e-4 per component, xi [0, 0.3, -0.3, 1, 1] with sigma 0.1).
/// Returns the clone times through `times`.
/// With ground_offset_sigma_m > 0 the state also has the ground offset
/// z_O_ground (0, with that prior sigma).
inline State stateWithClones(const std::vector<Pose>& T_G_I, std::vector<TimeNs>* times,
                             double ground_offset_sigma_m = 0.0) {
  StateInit init;
  init.use_ground_offset = ground_offset_sigma_m > 0.0;
  init.P_ground_offset = init.use_ground_offset ? ground_offset_sigma_m * ground_offset_sigma_m : 1.0;
  init.imu.R_G_I = T_G_I.front().R;
  init.imu.p_G_I = T_G_I.front().p;
  init.P_imu = Mat15::Identity() * 1e-4;
  init.xi << 0.0, 0.3, -0.3, 1.0, 1.0;
  init.P_xi = Mat5::Identity() * 1e-2;
  State state(init);
  times->clear();
  for (std::size_t k = 0; k < T_G_I.size(); ++k) {
    ImuState x = state.imu();
    x.R_G_I = T_G_I[k].R;
    x.p_G_I = T_G_I[k].p;
    state.applyImuPropagation(fromSeconds(0.2 * static_cast<double>(k + 1)), x, Mat15::Identity(),
                              Mat15::Identity() * 1e-6, Vec5::Zero());
    times->push_back(state.augmentClone());
  }
  return state;
}

}  // namespace skidvio::test
