#include "filter/odometry_preintegrator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace skidvio {
namespace {

// Below this |theta| the arc functions use their Taylor series (truncation
// error < 1e-18): the closed forms cancel catastrophically near zero.
constexpr double kSmallTheta = 1e-2;

Mat2 planarRotation(double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  Mat2 R;
  R << c, -s, s, c;
  return R;
}

// d/dyaw planarRotation(yaw) = J2 * planarRotation(yaw), J2 = [0 -1; 1 0].
Mat2 planarRotationJ2() {
  Mat2 J;
  J << 0.0, -1.0, 1.0, 0.0;
  return J;
}

Vec2 speedsAt(const std::vector<WheelSample>& samples, TimeNs t_ns) {
  const auto after = std::upper_bound(samples.begin(), samples.end(), t_ns,
                                      [](TimeNs t, const WheelSample& w) { return t < w.t_ns; });
  if (after == samples.begin()) return Vec2(samples.front().v_left, samples.front().v_right);
  if (after == samples.end()) return Vec2(samples.back().v_left, samples.back().v_right);
  const WheelSample& a = *(after - 1);
  const WheelSample& b = *after;
  const double f = static_cast<double>(t_ns - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  return Vec2(a.v_left + f * (b.v_left - a.v_left), a.v_right + f * (b.v_right - a.v_right));
}

// Longest part of [t0, t1] that does not lie between two consecutive samples
// closer than the part itself: the spacing of the samples that bracket each
// point, clipped to the interval, and any head or tail beyond the samples.
double maxUnbracketedGap(const std::vector<WheelSample>& samples, TimeNs t0, TimeNs t1) {
  TimeNs gap = 0;
  if (samples.front().t_ns > t0) gap = std::min(samples.front().t_ns, t1) - t0;
  if (samples.back().t_ns < t1) gap = std::max(gap, t1 - std::max(samples.back().t_ns, t0));
  auto it = std::upper_bound(samples.begin(), samples.end(), t0,
                             [](TimeNs t, const WheelSample& w) { return t < w.t_ns; });
  if (it != samples.begin()) --it;  // the last sample at or before t0 brackets t0
  for (; it + 1 != samples.end() && it->t_ns < t1; ++it) {
    gap = std::max(gap, std::min((it + 1)->t_ns, t1) - std::max(it->t_ns, t0));
  }
  return toSeconds(gap);
}

}  // namespace

Mat2 arcMatrix(double theta, Mat2* d_V_d_theta) {
  double a, b, da, db;
  if (std::abs(theta) < kSmallTheta) {
    const double t2 = theta * theta;
    a = 1.0 - t2 / 6.0 * (1.0 - t2 / 20.0 * (1.0 - t2 / 42.0));
    b = theta * (0.5 - t2 / 24.0 * (1.0 - t2 / 30.0));
    da = -theta / 3.0 * (1.0 - t2 / 10.0 * (1.0 - t2 / 28.0));
    db = 0.5 - t2 / 8.0 * (1.0 - t2 / 18.0 * (1.0 - t2 / 40.0));
  } else {
    const double s = std::sin(theta), c = std::cos(theta);
    const double one_minus_c = 2.0 * std::sin(0.5 * theta) * std::sin(0.5 * theta);  // no cancellation
    a = s / theta;
    b = one_minus_c / theta;
    da = (theta * c - s) / (theta * theta);
    db = (theta * s - one_minus_c) / (theta * theta);
  }
  if (d_V_d_theta) *d_V_d_theta << da, -db, db, da;
  Mat2 V;
  V << a, -b, b, a;
  return V;
}

OdometryPreintegrator::OdometryPreintegrator(const Xi& xi_lin, const OdometryNoise& noise)
    : xi_lin_(xi_lin), noise_(noise) {}

void OdometryPreintegrator::integrate(double dt_s, double o_l, double o_r) {
  if (!(dt_s > 0.0)) return;
  Mat35 d_vel_d_xi;
  Mat32 d_vel_d_o;
  const PlanarVelocity vel = icrVelocity(xi_lin_, o_l, o_r, &d_vel_d_xi, &d_vel_d_o);
  const Vec2 v_xy = vel.head<2>();
  const double theta = vel(2) * dt_s;
  Mat2 dV;
  const Mat2 V = arcMatrix(theta, &dV);
  const Mat2 R = planarRotation(s_(2));
  const Vec2 step = V * v_xy * dt_s;  // displacement in the step's start frame

  // s_next = s + [R(yaw) step; theta]; A = d s_next / d s, B = d s_next / d vel.
  Mat3 A = Mat3::Identity();
  A.block<2, 1>(0, 2) = planarRotationJ2() * R * step;
  Mat3 B = Mat3::Zero();
  B.block<2, 2>(0, 0) = R * V * dt_s;
  B.block<2, 1>(0, 2) = R * dV * v_xy * (dt_s * dt_s);
  B(2, 2) = dt_s;

  s_.head<2>() += R * step;
  s_(2) += theta;
  d_s_d_xi_ = A * d_s_d_xi_ + B * d_vel_d_xi;
  // Each track speed held over dt with white-noise density sigma_c has variance sigma_c^2 / dt.
  const double var_speed = noise_.speed_density * noise_.speed_density / dt_s;
  const Mat32 B_o = B * d_vel_d_o;
  P_s_ = A * P_s_ * A.transpose() + var_speed * B_o * B_o.transpose();
  distance_m_ += v_xy.norm() * dt_s;
}

OdometryIncrement OdometryPreintegrator::result() const {
  constexpr int kX = 0, kY = 1, kYaw = 2;
  // Rows of the planar state inside the 6-D tangent [dtheta; dp].
  constexpr int row_of[3] = {kPosePosOffset + 0, kPosePosOffset + 1, kPoseRotOffset + 2};

  OdometryIncrement inc;
  inc.xi_lin = xi_lin_;
  inc.distance_m = distance_m_;
  inc.yaw_rad = s_(kYaw);
  inc.T_Ob_Oe = Pose(Mat3(Eigen::AngleAxisd(s_(kYaw), Vec3::UnitZ())), Vec3(s_(kX), s_(kY), 0.0));
  for (int i = 0; i < 3; ++i) {
    inc.d_pose_d_xi.row(row_of[i]) = d_s_d_xi_.row(i);
    for (int j = 0; j < 3; ++j) inc.covariance(row_of[i], row_of[j]) = P_s_(i, j);
  }
  const double var_rp =
      noise_.roll_pitch_per_sqrt_m * noise_.roll_pitch_per_sqrt_m * distance_m_ + noise_.out_of_plane_floor_var;
  const double var_z = noise_.z_per_sqrt_m * noise_.z_per_sqrt_m * distance_m_ + noise_.out_of_plane_floor_var;
  inc.covariance(kPoseRotOffset + 0, kPoseRotOffset + 0) = var_rp;
  inc.covariance(kPoseRotOffset + 1, kPoseRotOffset + 1) = var_rp;
  inc.covariance(kPosePosOffset + 2, kPosePosOffset + 2) = var_z;
  return inc;
}

namespace {

// Calls step(dt_s, speeds) for the constant-speed steps of [t_begin, t_end]
// between consecutive sample times: each step at the mean of its two end
// speeds (linearly interpolated at the interval ends).
template <class Step>
void forEachSpeedStep(const std::vector<WheelSample>& samples, TimeNs t_begin_ns, TimeNs t_end_ns, Step step) {
  TimeNs t_a = t_begin_ns;
  Vec2 o_a = speedsAt(samples, t_a);
  auto it = std::upper_bound(samples.begin(), samples.end(), t_begin_ns,
                             [](TimeNs t, const WheelSample& w) { return t < w.t_ns; });
  for (; it != samples.end() && it->t_ns < t_end_ns; ++it) {
    const Vec2 o_b(it->v_left, it->v_right);
    step(toSeconds(it->t_ns - t_a), Vec2(0.5 * (o_a + o_b)));
    t_a = it->t_ns;
    o_a = o_b;
  }
  step(toSeconds(t_end_ns - t_a), Vec2(0.5 * (o_a + speedsAt(samples, t_end_ns))));
}

}  // namespace

OdometryIncrement preintegrateWheels(const std::vector<WheelSample>& samples, TimeNs t_begin_ns,
                                     TimeNs t_end_ns, const Xi& xi_lin, const OdometryNoise& noise) {
  if (samples.empty()) throw std::invalid_argument("preintegrateWheels: no wheel samples");
  if (t_end_ns < t_begin_ns) throw std::invalid_argument("preintegrateWheels: t_end before t_begin");
  OdometryPreintegrator integrator(xi_lin, noise);
  forEachSpeedStep(samples, t_begin_ns, t_end_ns,
                   [&](double dt_s, const Vec2& o) { integrator.integrate(dt_s, o(0), o(1)); });
  OdometryIncrement inc = integrator.result();
  inc.t_begin_ns = t_begin_ns;
  inc.t_end_ns = t_end_ns;
  inc.max_gap_s = maxUnbracketedGap(samples, t_begin_ns, t_end_ns);
  return inc;
}

Vec2 yawMatchingSpeedOffset(const OdometryIncrement& increment, double target_yaw_rad) {
  const Xi& xi = increment.xi_lin;
  const double duration_s = toSeconds(increment.t_end_ns - increment.t_begin_ns);
  // w_z = (alpha_r o_r - alpha_l o_l) / dY is linear in the speeds: shifting
  // o_l by -d and o_r by +d adds (alpha_l + alpha_r) d / dY over the interval.
  const double turn_per_offset =
      duration_s * (xi(XiIndex::alpha_l) + xi(XiIndex::alpha_r)) / (xi(XiIndex::Y_l) - xi(XiIndex::Y_r));
  if (!(duration_s > 0.0) || !std::isfinite(turn_per_offset) || turn_per_offset <= 0.0) return Vec2::Zero();
  const double d = (target_yaw_rad - increment.yaw_rad) / turn_per_offset;
  return Vec2(-d, d);
}

Vec2 denoisedSpeeds(const std::vector<WheelSample>& samples, const OdometryIncrement& increment,
                    double target_yaw_rad) {
  const double duration_s = toSeconds(increment.t_end_ns - increment.t_begin_ns);
  // The interval's mean speeds, over the same steps as preintegrateWheels.
  Vec2 integral = Vec2::Zero();
  forEachSpeedStep(samples, increment.t_begin_ns, increment.t_end_ns,
                   [&](double dt_s, const Vec2& o) { integral += o * dt_s; });
  // Yaw is linear in the speeds, so the mean speeds turn by increment.yaw_rad
  // and the yaw-matching offset applies to them unchanged.
  return integral / duration_s + yawMatchingSpeedOffset(increment, target_yaw_rad);
}

OdometryIncrement constantSpeedIncrement(const OdometryIncrement& increment, const Vec2& o) {
  OdometryPreintegrator integrator(increment.xi_lin, OdometryNoise{});
  integrator.integrate(toSeconds(increment.t_end_ns - increment.t_begin_ns), o(0), o(1));
  OdometryIncrement out = integrator.result();
  out.t_begin_ns = increment.t_begin_ns;
  out.t_end_ns = increment.t_end_ns;
  return out;
}

Mat65 denoisedXiJacobian(const std::vector<WheelSample>& samples, const OdometryIncrement& increment,
                         double target_yaw_rad) {
  if (!(increment.t_end_ns > increment.t_begin_ns)) return increment.d_pose_d_xi;
  return constantSpeedIncrement(increment, denoisedSpeeds(samples, increment, target_yaw_rad)).d_pose_d_xi;
}

}  // namespace skidvio
