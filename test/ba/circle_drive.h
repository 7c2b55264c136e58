#pragma once
/// Noiseless data of a robot driving a circle on level ground at constant
/// speed with a constant xi (for the BA's exactness tests): every BA factor
/// is exact there (constant body rates: the IMU's closed-form step and the
/// wheels' arc integration are exact, the ground is the plane z = 0), so the
/// truth is a zero-cost point of the window. Optionally parked (speed 0).
#include <random>
#include <vector>

#include "core/icr_model.h"
#include "core/pinhole_radtan_camera.h"
#include "core/pose.h"
#include "core/sensor_data.h"

namespace skidvio::test {

struct CircleDrive {
  Xi xi = (Xi() << 0.03, 0.31, -0.27, 0.94, 0.91).finished();
  double speed_m_s = 1.0, yaw_rate_rad_s = 0.1;
  Pose T_I_O = Pose(Exp(Vec3(0.01, -0.02, 0.0)), Vec3(-0.1, 0.02, -0.3));
  /// Camera looking along O's x axis (C: z forward, x right, y down).
  Pose T_I_C;
  std::shared_ptr<const CameraModel> camera;
  std::vector<Vec3> landmarks_G;

  CircleDrive() {
    Mat3 R_O_C;
    R_O_C << 0, 0, 1, -1, 0, 0, 0, -1, 0;
    T_I_C = T_I_O * Pose(R_O_C, Vec3(0.2, 0.0, 0.5));
    CameraIntrinsics k;
    k.fx = k.fy = 450.0;
    k.cx = 320.0;
    k.cy = 200.0;
    k.width = 640;
    k.height = 400;
    k.distortion_coeffs = {0.0, 0.0, 0.0, 0.0};
    camera = std::make_shared<PinholeRadtanCamera>(k);
    // Points on walls inside and outside the circle, 0-3 m high.
    std::mt19937 rng(41);
    std::uniform_real_distribution<double> angle(0.0, 2.0 * M_PI), height(0.0, 3.0), side(0.0, 1.0);
    const double R = radius();
    for (int i = 0; i < 600; ++i) {
      const double a = angle(rng), r = side(rng) < 0.5 ? R - 6.0 : R + 8.0;
      landmarks_G.push_back(Vec3(r * std::sin(a), R - r * std::cos(a), height(rng)));
    }
  }
  double radius() const { return yaw_rate_rad_s != 0.0 ? speed_m_s / yaw_rate_rad_s : 0.0; }
  /// Body velocity of O in O under the ICR model (v_y = -X_v w_z).
  Vec3 v_O() const { return Vec3(speed_m_s, -xi(XiIndex::X_v) * yaw_rate_rad_s, 0.0); }
  Vec3 w_O() const { return Vec3(0.0, 0.0, yaw_rate_rad_s); }

  /// T_G_O at t: G at O's start pose, yaw about z.
  Pose T_G_O(double t) const {
    const double w = yaw_rate_rad_s, psi = w * t;
    const Vec3 v = v_O();
    Vec3 p;
    if (w == 0.0) {
      p = v * t;
    } else {
      // integral of Rz(w s) v ds.
      const double s = std::sin(psi), c = std::cos(psi);
      p = Vec3((v.x() * s - v.y() * (1.0 - c)) / w, (v.x() * (1.0 - c) + v.y() * s) / w, 0.0);
    }
    return Pose(Exp(Vec3(0.0, 0.0, psi)), p);
  }
  Pose T_G_I(double t) const { return T_G_O(t) * T_I_O.inverse(); }
  Vec3 v_G_I(double t) const {
    const Vec3 r_O = T_I_O.inverse().p;  // I's origin in O
    return T_G_O(t).R * (v_O() + w_O().cross(r_O));
  }

  std::vector<ImuSample> imu(double duration_s, double rate_hz = 200.0) const {
    const Vec3 r_O = T_I_O.inverse().p;
    const Vec3 g_G(0.0, 0.0, -9.81);
    const Mat3 R_I_O = T_I_O.R;
    // Constant body rates: a_G = R_G_O (w x (v + w x r)), and R_G_O^T g = g (yaw only).
    const Vec3 a_O = w_O().cross(v_O() + w_O().cross(r_O));
    std::vector<ImuSample> out;
    for (int i = 0; i <= static_cast<int>(duration_s * rate_hz); ++i)
      out.push_back({fromSeconds(i / rate_hz), R_I_O * w_O(), R_I_O * (a_O - g_G)});
    return out;
  }

  std::vector<WheelSample> wheels(double duration_s, double rate_hz = 100.0) const {
    const double w = yaw_rate_rad_s, v = speed_m_s;
    const double o_l = (v - xi(XiIndex::Y_l) * w) / xi(XiIndex::alpha_l);
    const double o_r = (v - xi(XiIndex::Y_r) * w) / xi(XiIndex::alpha_r);
    std::vector<WheelSample> out;
    for (int i = 0; i <= static_cast<int>(duration_s * rate_hz); ++i) out.push_back({fromSeconds(i / rate_hz), o_l, o_r});
    return out;
  }

  FeatureFrame frame(double t) const {
    FeatureFrame f;
    f.t_ns = fromSeconds(t);
    const Pose T_C_G = (T_G_I(t) * T_I_C).inverse();
    for (std::size_t i = 0; i < landmarks_G.size(); ++i) {
      const Vec3 p_C = T_C_G * landmarks_G[i];
      if (p_C.z() < 1.0 || p_C.z() > 30.0) continue;
      const Vec2 uv = camera->distort(p_C.head<2>() / p_C.z());
      if (uv.x() < 0 || uv.y() < 0 || uv.x() > 640 || uv.y() > 400) continue;
      f.features.push_back({static_cast<std::int64_t>(i), uv});
    }
    return f;
  }
};

}  // namespace skidvio::test
