#pragma once
/// IMU propagation of the filter state: mean, error-state transition Phi and
/// discrete noise Qd between two times (DESIGN.md sections 2, 4, 5;
/// derivation in docs/filter_state.md "Propagation").
///
/// Measurement model (DESIGN.md section 2):
///   w_m = w_I + b_g + n_g,   a_m = R_G_I^T (a_G - g_G) + b_a + n_a,
///   d b_g / dt = n_wg,  d b_a / dt = n_wa,  g_G = [0, 0, -|g|].
///
/// Between consecutive IMU samples (the end samples interpolated at the
/// interval's ends) the bias-corrected rates w = w_m - b_g, a = a_m - b_a are
/// the average of the two samples, held constant, and the mean is integrated
/// in closed form on SO(3) (exact for constant body rates):
///   R1 = R0 Exp(w dt)
///   v1 = v0 + g dt   + R0 dt   J1(w dt) a,   J1 = sum_n K^n / (n+1)! (= left Jacobian)
///   p1 = p0 + v0 dt + g dt^2/2 + R0 dt^2 J2(w dt) a,   J2 = sum_n K^n / (n+2)!
/// Phi is the exact Jacobian of that step (checked against numerical
/// differentiation in test/filter/imu_propagator_test.cpp); with FEJ its
/// attitude columns are evaluated at the first estimates (Li & Mourikis 2013).
///
/// No heap allocation per IMU sample: the steps use fixed-size matrices, and
/// the covariance is touched once per propagate() call.
#include <vector>

#include "core/sensor_data.h"
#include "core/types.h"
#include "filter/imu_state.h"
#include "filter/state.h"

namespace skidvio {

/// Continuous-time IMU noise densities (Kalibr's names in brackets).
/// Defaults: an ADIS16448-class MEMS IMU (EuRoC).
struct ImuNoise {
  double sigma_gyro = 1.6968e-4;        ///< gyro white noise [gyroscope_noise_density], rad/s/sqrt(Hz)
  double sigma_accel = 2.0e-3;          ///< accel white noise [accelerometer_noise_density], m/s^2/sqrt(Hz)
  double sigma_gyro_bias = 1.9393e-5;   ///< gyro bias random walk [gyroscope_random_walk], rad/s^2/sqrt(Hz)
  double sigma_accel_bias = 3.0e-3;     ///< accel bias random walk [accelerometer_random_walk], m/s^3/sqrt(Hz)
};

/// Honest process noise while the IMU data has a gap (docs/filter_state.md
/// "IMU gaps"). Inside a gap of length L (spacing of the two samples around a
/// step, or the time since the last sample when it is held) the readings used
/// are interpolated or held, not measured: the true rate and specific force
/// differ from them by an unknown amount, modelled as extra white noise of
/// density sigma^2 L on w and a. Over the whole gap this adds the variance of
/// a constant reading error of sigma: rotation ~ sigma_gyro L, velocity ~
/// sigma_accel L, whatever the number of steps the gap is cut into.
struct ImuGapNoise {
  /// Sample spacing above which the readings count as missing, s. The
  /// estimator sets it from the data (EstimatorOptions::imu_gap_spacings)
  /// unless the config fixes it.
  double max_gap_s = 0.025;
  double sigma_gyro = 0.5;    ///< rad/s: unknown deviation of the angular rate from the bridged reading
  double sigma_accel = 2.0;   ///< m/s^2: unknown deviation of the specific force from the bridged reading
};

/// Everything the propagator needs; a config loader maps its options here.
struct PropagatorParams {
  ImuNoise noise;
  ImuGapNoise gap;
  /// Random walk of xi: Qd_xi = diag(sigma^2) dt. Units of xi per sqrt(s):
  /// [X_v, Y_l, Y_r] in m/sqrt(s), [alpha_l, alpha_r] in 1/sqrt(s).
  Vec5 sigma_xi_rw = (Vec5() << 1e-3, 1e-3, 1e-3, 1e-3, 1e-3).finished();
  double gravity_magnitude = 9.81;  ///< m/s^2; g_G = [0, 0, -gravity_magnitude]
  bool use_fej = true;              ///< evaluate Phi at the first estimates
};

/// How one propagation went; the caller decides whether to report it.
struct PropagationReport {
  int num_steps = 0;        ///< integration steps (sample intervals) used
  TimeNs uncovered_ns = 0;  ///< part of [t0, t1] outside the samples (nearest sample held)
  double max_step_s = 0.0;  ///< longest step, s (a gap in the IMU data shows here)
  /// The longest IMU data gap a step of [t0, t1] fell in: the spacing of the
  /// samples around the step, or, outside the data, the time from the nearest
  /// sample to the far end of the step (the reading is held). 0 without steps.
  double max_gap_s = 0.0;
  TimeNs gap_begin_ns = 0;  ///< time of the sample that starts that gap (the held one outside the data)
  bool gap_closed = true;   ///< a sample after that gap exists (false: still extrapolating)
  double gap_inflated_s = 0.0;  ///< time of [t0, t1] propagated with the gap noise (gap > gap.max_gap_s), s
};

/// The IMU part of a propagation over [t0, t1].
struct ImuPropagation {
  ImuState imu;                  ///< mean at t1
  Mat15 Phi = Mat15::Identity(); ///< d(error at t1) / d(error at t0), ImuErr order
  Mat15 Qd = Mat15::Zero();      ///< discrete noise over the interval
  PropagationReport report;
};

/// Mean of one step with the bias-corrected rates w_hat (rad/s, in I) and
/// a_hat (m/s^2, specific force in I) held constant over dt_s (formulas in the
/// file comment). Biases are carried over.
ImuState integrateImuStep(const ImuState& x0, const Vec3& w_hat, const Vec3& a_hat, double dt_s, const Vec3& g_G);

/// Error-state transition of one step, written through the step's end points:
///   Phi_tt = R1^T R0          Phi_t,bg = -Jr(w dt) dt
///   Phi_pt = -[p1 - p0 - v0 dt - g dt^2/2]x R0   Phi_pv = I dt
///   Phi_vt = -[v1 - v0 - g dt]x R0
///   Phi_p,bg = -R0 dt^3 d(J2(phi) a)/d(phi)   Phi_p,ba = -R0 dt^2 J2(phi)
///   Phi_v,bg = -R0 dt^2 d(J1(phi) a)/d(phi)   Phi_v,ba = -R0 dt   J1(phi)
/// x0_lin supplies (R0, p0, v0): the current estimate gives the exact Jacobian
/// of integrateImuStep; the first estimate gives the FEJ Phi. x1 is the
/// propagated mean at the end of the step.
Mat15 imuStepTransition(const ImuState& x0_lin, const ImuState& x1, const Vec3& w_hat, const Vec3& a_hat,
                        double dt_s, const Vec3& g_G);

/// Discrete noise of one step: the white noises, held constant over the step
/// with variance sigma^2 / dt, enter exactly like the biases, so their
/// Jacobians are the bias columns of Phi_step (rows theta, p, v); the bias
/// random walks add sigma_b^2 dt on the bias diagonal.
Mat15 imuStepNoise(const Mat15& Phi_step, double dt_s, const ImuNoise& noise);

/// The reading at t_ns: interpolated linearly between its neighbours, the
/// nearest sample held outside the data (as the propagation does). Throws
/// std::invalid_argument when samples is empty.
ImuSample imuSampleAt(const std::vector<ImuSample>& samples, TimeNs t_ns);

class ImuPropagator {
 public:
  /// Throws std::invalid_argument when a sigma is negative or not finite, or
  /// the gravity magnitude is not positive.
  explicit ImuPropagator(const PropagatorParams& params);

  const PropagatorParams& params() const { return params_; }
  /// The spacing above which readings count as missing (s, > 0): the
  /// estimator sets it from the measured sample spacing.
  void setMaxGapS(double max_gap_s);
  /// g_G = [0, 0, -|g|], m/s^2.
  const Vec3& gravity() const { return g_G_; }

  /// Propagates the state's IMU mean and covariance from state.timeNs() to
  /// t1_ns (xi and m get their random walk), through State::applyImuPropagation.
  /// `samples`: sorted by time; those around [t0, t1] are used, the end
  /// samples interpolated linearly (held when the samples do not reach).
  /// Throws std::invalid_argument when samples is empty or not increasing, or t1 < t0.
  PropagationReport propagate(State& state, const std::vector<ImuSample>& samples, TimeNs t1_ns) const;

  /// The IMU part alone: mean, Phi (FEJ when params().use_fej, evaluated at
  /// x0_fej at the start and at the propagated means after) and Qd over [t0, t1].
  ImuPropagation propagateImu(const ImuState& x0, const ImuState& x0_fej, const std::vector<ImuSample>& samples,
                              TimeNs t0_ns, TimeNs t1_ns) const;

  /// The mean alone (e.g. the pose predicted at an image time).
  ImuState predictMean(const ImuState& x0, const std::vector<ImuSample>& samples, TimeNs t0_ns,
                       TimeNs t1_ns) const;

 private:
  PropagatorParams params_;
  Vec3 g_G_;
};

}  // namespace skidvio
