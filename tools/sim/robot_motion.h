#pragma once
/// The true motion of the robot base O (docs/simulator.md "Motion").
///
/// State: planar position (x, y) in G and a heading psi about the surface
/// normal; the pose is
///   p_G_O = [x, y, h(x, y)],   R_G_O = R_tilt(n(x, y)) * Rz(psi),
/// with n the terrain's upward unit normal and R_tilt the smallest rotation
/// taking e3 to n. The body velocity comes from the ICR model with the TRUE xi
/// (DESIGN.md section 3) plus slip: v_O = [v_x, v_y, 0], w_O,z = w_z, so
///   [xdot, ydot] = first two rows of R_G_O [v_x, v_y, 0]   (tangent to the ground)
///   psidot       = w_z - (R_tilt^T dR_tilt/dt)_z
/// The body's roll and pitch rates are what the terrain's curvature makes
/// them. Integration is RK4 at <= 1 ms; sensor values come from Taylor jets
/// of the same formulas (exact derivatives, no numerical differentiation).
#include <array>

#include "core/pose.h"
#include "tools/sim/jet_geometry.h"
#include "tools/sim/terrain.h"
#include "tools/sim/true_xi.h"
#include "tools/sim/wheel_command.h"

namespace skidvio::sim {

struct PlanarState {
  double x = 0.0, y = 0.0;  ///< G, m
  double psi = 0.0;         ///< heading about the surface normal, rad (not wrapped)
};

/// Everything the sensors need at one instant.
struct TrueKinematics {
  Pose T_G_O;
  Vec3 v_G_O = Vec3::Zero();  ///< velocity of O in G, m/s
  Vec3 a_G_O = Vec3::Zero();  ///< acceleration of O in G, m/s^2
  Mat3 dR_G_O = Mat3::Zero();   ///< dR_G_O/dt
  Mat3 ddR_G_O = Mat3::Zero();  ///< d2R_G_O/dt2
  Vec3 w_O = Vec3::Zero();    ///< angular velocity of O in O, rad/s
  double o_l = 0.0, o_r = 0.0;  ///< true track speeds, m/s
  Vec3 model_velocity = Vec3::Zero();  ///< ICR [v_x, v_y, w_z] with the true xi, no slip
  Xi xi = Xi::Zero();
};

class RobotMotion {
 public:
  RobotMotion(const Terrain& terrain, const TrueXi& xi, const WheelCommand& command)
      : terrain_(terrain), xi_(xi), command_(command) {}

  /// R_G_O(x, y, psi) for double or Jet scalars.
  template <class T>
  M3<T> rotation(const T& x, const T& y, const T& psi) const;

  /// Time derivative of the state at (s, t) as jets of order N; s must hold
  /// correct coefficients up to order N for the result to be correct to N.
  template <int N>
  std::array<Jet<N>, 3> derivative(const std::array<Jet<N>, 3>& s, const Jet<N>& t) const;

  /// One RK4 step of h seconds from time t (s since start).
  PlanarState step(const PlanarState& s, double t, double h) const;

  /// Pose, velocities and accelerations at (s, t), exact for the ODE.
  TrueKinematics kinematics(const PlanarState& s, double t) const;

  /// Yaw of O's x axis projected on the horizontal plane of G, rad.
  double horizontalYaw(const PlanarState& s) const;

 private:
  const Terrain& terrain_;
  const TrueXi& xi_;
  const WheelCommand& command_;
};

// ---- templates ----

template <class T>
M3<T> RobotMotion::rotation(const T& x, const T& y, const T& psi) const {
  using std::sqrt;
  T h, hx, hy;
  terrain_.heightAndGradient(x, y, h, hx, hy);
  const T inv_len = 1.0 / sqrt(hx * hx + hy * hy + 1.0);
  const T nz = inv_len;
  const T kx = hy * inv_len;   // k = e3 x n = (-n_y, n_x, 0), n = (-hx, -hy, 1) / len
  const T ky = -hx * inv_len;
  const T f = 1.0 / (nz + 1.0);
  // R_tilt = I + K + K^2 / (1 + n_z), K = skew([kx, ky, 0]).
  M3<T> Rt;
  Rt[0][0] = 1.0 - ky * ky * f;
  Rt[0][1] = kx * ky * f;
  Rt[0][2] = ky;
  Rt[1][0] = kx * ky * f;
  Rt[1][1] = 1.0 - kx * kx * f;
  Rt[1][2] = -kx;
  Rt[2][0] = -ky;
  Rt[2][1] = kx;
  Rt[2][2] = 1.0 - (kx * kx + ky * ky) * f;
  return matMul(Rt, rotZ(psi));
}

template <int N>
std::array<Jet<N>, 3> RobotMotion::derivative(const std::array<Jet<N>, 3>& s, const Jet<N>& t) const {
  using J = Jet<N>;
  J o_l, o_r;
  command_.eval(t, o_l, o_r);
  const Xi5<J> xi = xi_.xi(t);
  const J& X_v = xi[0];
  const J& Y_l = xi[1];
  const J& Y_r = xi[2];
  const J a_l = xi[3] * o_l;
  const J a_r = xi[4] * o_r;
  const J inv_dY = 1.0 / (Y_l - Y_r);
  J dv_y, dw_z;
  xi_.slip(t, o_l, o_r, dv_y, dw_z);
  // DESIGN.md section 3 (paper eq. ICRmat_5par), plus slip.
  const J v_x = (Y_l * a_r - Y_r * a_l) * inv_dY;
  const J v_y = X_v * (a_l - a_r) * inv_dY + dv_y;
  const J w_z = (a_r - a_l) * inv_dY + dw_z;

  const M3<J> R = rotation(s[0], s[1], s[2]);
  std::array<J, 3> d;
  d[0] = R[0][0] * v_x + R[0][1] * v_y;
  d[1] = R[1][0] * v_x + R[1][1] * v_y;
  // Tilt rate: R_tilt along x(t), y(t) with one order to spare.
  Jet<N + 1> x1 = raiseOrder(s[0]);
  Jet<N + 1> y1 = raiseOrder(s[1]);
  x1.c[N + 1] = d[0].c[N] / (N + 1);
  y1.c[N + 1] = d[1].c[N] / (N + 1);
  const M3<Jet<N + 1>> Rt1 = rotation(x1, y1, Jet<N + 1>(0.0));
  const M3<J> dRt = derivativeJet<N>(Rt1);
  M3<J> Rt;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k <= N; ++k) Rt[r][c].c[k] = Rt1[r][c].c[k];
  const V3<J> omega_tilt = unskewPart(matTransposeMul(Rt, dRt));
  d[2] = w_z - omega_tilt[2];
  return d;
}

}  // namespace skidvio::sim
