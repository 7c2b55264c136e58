#pragma once
/// Wheel-odometry preintegration between two clone times (paper eqs.
/// propagated_raw2 / propagated_raw, DESIGN.md section 6; derivation in
/// docs/odometry_constraint.md).
///
/// Integrates the ICR body velocity g(xi, o_l, o_r) of the odometer frame O
/// from O_{k-1} (R = I, p = 0) to O_k under the planar assumption (paper
/// selection matrix Pi), piecewise-constant wheel speeds over each step, with
/// exact arc integration inside a step. Produces the relative pose of O_k in
/// O_{k-1}, its Jacobian w.r.t. xi and its covariance from the wheel noise,
/// plus the out-of-plane (z, roll, pitch) terrain-roughness noise.
///
/// Tangent order of the relative pose everywhere: [dtheta (3); dp (3)], with
/// dR = dR_hat Exp(dtheta) and dp = dp_hat + delta_p (as core/pose.h).
#include <vector>

#include "core/icr_model.h"
#include "core/pose.h"
#include "core/sensor_data.h"

namespace skidvio {

struct OdometryNoise {
  /// Continuous-time white-noise density of each track speed, m/s/sqrt(Hz).
  /// A sensor with per-sample std sigma_d at rate f has density sigma_d / sqrt(f).
  double speed_density = 0.01;
  /// Terrain roughness: std of the out-of-plane position (z), m per sqrt(m) travelled.
  double z_per_sqrt_m = 0.01;
  /// Terrain roughness: std of roll and pitch, rad per sqrt(m) travelled.
  double roll_pitch_per_sqrt_m = 0.005;
  /// Floor of the out-of-plane variances (m^2 and rad^2; 0.3 mm / 0.3 mrad),
  /// for a robot spinning in place. At 1e-8 these rows
  /// were as precise as the rounding of P (whose clones duplicate the IMU
  /// pose, so it is singular up to ~-5e-9): an update then turned that into
  /// a negative variance and a filter reset (paper-loop seed 1, 379.7 s, with
  /// the manifold's adaptive walk holding z, roll and pitch tightly). 1e-6
  /// cost hills seed 4 (0.47 -> 0.69 % drift).
  double out_of_plane_floor_var = 1e-7;
};

/// The relative motion of O between two times, with what the EKF update needs.
struct OdometryIncrement {
  TimeNs t_begin_ns = 0;
  TimeNs t_end_ns = 0;
  Pose T_Ob_Oe;                         ///< pose of O at t_end in O at t_begin (planar: yaw + x, y)
  Mat65 d_pose_d_xi = Mat65::Zero();    ///< d [dtheta; dp] / d xi at xi_lin
  Mat6 covariance = Mat6::Zero();       ///< of [dtheta; dp], wheel noise + roughness
  Xi xi_lin = Xi::Zero();               ///< xi the increment was integrated with
  double distance_m = 0.0;              ///< path length of O
  double yaw_rad = 0.0;                 ///< signed yaw change (not wrapped)
  /// Largest spacing (s) of the wheel samples over [t_begin, t_end] (clipped to
  /// it), counting a head or tail that no sample covers: above a few sample
  /// periods the speeds were interpolated or held over a gap, and the caller
  /// should distrust or drop the increment.
  double max_gap_s = 0.0;
};

/// Accumulates constant-speed steps. Cheap: fixed-size 3x3 algebra per step.
class OdometryPreintegrator {
 public:
  OdometryPreintegrator(const Xi& xi_lin, const OdometryNoise& noise);

  /// One step of dt_s seconds at constant track speeds o_l, o_r (m/s).
  void integrate(double dt_s, double o_l, double o_r);

  /// The increment so far (times are left for the caller to fill in).
  OdometryIncrement result() const;

 private:
  Xi xi_lin_;
  OdometryNoise noise_;
  // Planar state s = [x, y, yaw] of O(t) in O_{k-1}, its Jacobian w.r.t. xi
  // and its covariance from the wheel noise.
  Vec3 s_ = Vec3::Zero();
  Eigen::Matrix<double, 3, 5> d_s_d_xi_ = Eigen::Matrix<double, 3, 5>::Zero();
  Mat3 P_s_ = Mat3::Zero();
  double distance_m_ = 0.0;
};

/// Preintegrates the wheel samples between t_begin and t_end. The speeds at
/// any time are linearly interpolated between the neighbouring samples (held
/// constant beyond the first/last sample); each step between consecutive
/// sample times uses the mean of its two end speeds, so constant speeds are
/// integrated exactly. `samples` must be sorted by time; it needs no sample
/// exactly at t_begin or t_end.
OdometryIncrement preintegrateWheels(const std::vector<WheelSample>& samples, TimeNs t_begin_ns,
                                     TimeNs t_end_ns, const Xi& xi_lin, const OdometryNoise& noise);

/// The speed shift (left, right) = (-d, +d) that makes the increment's wheel
/// speeds turn by target_yaw_rad over its interval with its xi_lin.
Vec2 yawMatchingSpeedOffset(const OdometryIncrement& increment, double target_yaw_rad);

/// d [dtheta; dp] / d xi of `increment`, evaluated not at its noisy samples
/// but at constant speeds over its interval: the mean speeds shifted by
/// yawMatchingSpeedOffset(increment, target_yaw_rad). With target_yaw_rad the
/// clones' yaw, the Jacobian no longer carries the wheel noise that the
/// increment's yaw and lateral position share (errors in variables, see
/// docs/odometry_constraint.md "Denoised xi Jacobian"). Returns the
/// increment's own Jacobian for an empty interval.
Mat65 denoisedXiJacobian(const std::vector<WheelSample>& samples, const OdometryIncrement& increment,
                      double target_yaw_rad);

/// The constant speeds (o_l, o_r) denoisedXiJacobian evaluates at. The
/// interval must not be empty.
Vec2 denoisedSpeeds(const std::vector<WheelSample>& samples, const OdometryIncrement& increment,
                    double target_yaw_rad);

/// The increment's interval driven at constant speeds o with its xi_lin:
/// the relative pose and d/dxi (no noise, no roughness).
OdometryIncrement constantSpeedIncrement(const OdometryIncrement& increment, const Vec2& o);

/// Planar arc integration of a constant body velocity over one step: the
/// displacement in the step's start frame is V(theta) [v_x, v_y] dt with
/// theta = w_z dt and V = [a -b; b a], a = sin(theta)/theta,
/// b = (1 - cos(theta))/theta (series near theta = 0). Returns V, and its
/// derivative w.r.t. theta through d_V_d_theta.
Mat2 arcMatrix(double theta, Mat2* d_V_d_theta = nullptr);

}  // namespace skidvio
