#include "tools/sim/robot_motion.h"

#include <cmath>

namespace skidvio::sim {

namespace {
using J0 = Jet<0>;
std::array<J0, 3> toJets(const PlanarState& s) { return {J0(s.x), J0(s.y), J0(s.psi)}; }
}  // namespace

PlanarState RobotMotion::step(const PlanarState& s, double t, double h) const {
  const std::array<J0, 3> y0 = toJets(s);
  auto f = [&](const std::array<J0, 3>& y, double tt) { return derivative<0>(y, J0(tt)); };
  auto add = [](const std::array<J0, 3>& y, const std::array<J0, 3>& k, double a) {
    return std::array<J0, 3>{J0(y[0].c[0] + a * k[0].c[0]), J0(y[1].c[0] + a * k[1].c[0]),
                             J0(y[2].c[0] + a * k[2].c[0])};
  };
  const auto k1 = f(y0, t);
  const auto k2 = f(add(y0, k1, 0.5 * h), t + 0.5 * h);
  const auto k3 = f(add(y0, k2, 0.5 * h), t + 0.5 * h);
  const auto k4 = f(add(y0, k3, h), t + h);
  PlanarState out;
  out.x = s.x + h / 6.0 * (k1[0].c[0] + 2.0 * k2[0].c[0] + 2.0 * k3[0].c[0] + k4[0].c[0]);
  out.y = s.y + h / 6.0 * (k1[1].c[0] + 2.0 * k2[1].c[0] + 2.0 * k3[1].c[0] + k4[1].c[0]);
  out.psi = s.psi + h / 6.0 * (k1[2].c[0] + 2.0 * k2[2].c[0] + 2.0 * k3[2].c[0] + k4[2].c[0]);
  return out;
}

TrueKinematics RobotMotion::kinematics(const PlanarState& s, double t) const {
  constexpr int N = 2;
  using J = Jet<N>;
  // Taylor coefficients of the state by fixed-point passes. psidot's order k
  // needs x, y to order k + 1 (the tilt rate), so a pass raises the correct
  // order of (x, y) and of psi alternately: 2N passes give all N orders.
  std::array<J, 3> sj = {J(s.x), J(s.y), J(s.psi)};
  const J tj = J::variable(t);
  for (int pass = 0; pass < 2 * N; ++pass) {
    const std::array<J, 3> d = derivative<N>(sj, tj);
    for (int i = 0; i < 3; ++i)
      for (int k = 1; k <= N; ++k) sj[i].c[k] = d[i].c[k - 1] / k;
  }
  J h, hx, hy;
  terrain_.heightAndGradient(sj[0], sj[1], h, hx, hy);
  const M3<J> R = rotation(sj[0], sj[1], sj[2]);

  TrueKinematics k;
  k.T_G_O.R = derivativeOf(R, 0);
  k.T_G_O.p = Vec3(s.x, s.y, h.value());
  k.v_G_O = Vec3(sj[0].derivative(1), sj[1].derivative(1), h.derivative(1));
  k.a_G_O = Vec3(sj[0].derivative(2), sj[1].derivative(2), h.derivative(2));
  k.dR_G_O = derivativeOf(R, 1);
  k.ddR_G_O = derivativeOf(R, 2);
  k.w_O = unskew(k.T_G_O.R.transpose() * k.dR_G_O);
  double o_l, o_r;
  command_.eval(t, o_l, o_r);
  k.o_l = o_l;
  k.o_r = o_r;
  k.xi = xi_.xiValue(t);
  k.model_velocity = icrVelocity(k.xi, o_l, o_r);
  return k;
}

double RobotMotion::horizontalYaw(const PlanarState& s) const {
  const M3<double> R = rotation(s.x, s.y, s.psi);
  return std::atan2(R[1][0], R[0][0]);
}

}  // namespace skidvio::sim
