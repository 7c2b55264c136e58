#include "filter/imu_propagator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/so3.h"

namespace skidvio {
namespace {

// ---------------------------------------------------------------------------
// The series J_m(phi) = sum_{n>=0} K^n / (n+m)!, K = skew(phi), theta = |phi|.
// With K^3 = -theta^2 K it is  J_m = I/m! + c(m+1) K + c(m+2) K^2  where
//   c(j) = sum_{k>=0} (-theta^2)^k / (2k+j)!
//   c(2) = (1 - cos)/theta^2,  c(3) = (theta - sin)/theta^3,  c(4) = (theta^2/2 - 1 + cos)/theta^4.
// J_1 is the left Jacobian, int_0^1 Exp(s phi) ds; J_2 = int_0^1 int_0^s Exp(u phi) du ds.
// Below theta = 1 the series (11 terms, error < 1/22!) replaces the closed
// forms, whose cancellations would cost digits at small angles.
constexpr double kSeriesBelow = 1.0;
constexpr int kSeriesTerms = 11;

// 1/n! for the series, n < kMaxFactorial.
constexpr int kMaxFactorial = 2 * kSeriesTerms + 5;
struct InverseFactorials {
  double v[kMaxFactorial] = {};
  constexpr InverseFactorials() {
    v[0] = 1.0;
    for (int n = 1; n < kMaxFactorial; ++n) v[n] = v[n - 1] / n;
  }
};
constexpr InverseFactorials kInvFactorial;

struct Coeff {
  double value;           // c(j)
  double deriv_over_theta;  // c'(theta) / theta, finite at 0
};

Coeff seriesCoeff(int j, double theta) {
  const double t2 = theta * theta;
  if (theta < kSeriesBelow) {
    double value = 0.0, deriv = 0.0, pow_k = 1.0;  // pow_k = (-t2)^k
    for (int k = 0; k < kSeriesTerms; ++k) {
      value += pow_k * kInvFactorial.v[2 * k + j];
      pow_k *= -t2;
    }
    // c'/theta = sum_{k>=1} (-1)^k 2k theta^(2k-2) / (2k+j)!, and (-1)^k theta^(2k-2) = -(-t2)^(k-1).
    double pow_km1 = 1.0;  // (-t2)^(k-1)
    for (int k = 1; k < kSeriesTerms; ++k) {
      deriv += -2.0 * k * pow_km1 * kInvFactorial.v[2 * k + j];
      pow_km1 *= -t2;
    }
    return {value, deriv};
  }
  const double s = std::sin(theta), c = std::cos(theta);
  switch (j) {
    case 2:
      return {(1.0 - c) / t2, (theta * s - 2.0 * (1.0 - c)) / (t2 * t2)};
    case 3:
      return {(theta - s) / (t2 * theta), ((1.0 - c) * theta - 3.0 * (theta - s)) / (t2 * t2 * theta)};
    case 4: {
      const double n4 = 0.5 * t2 - 1.0 + c;
      return {n4 / (t2 * t2), ((theta - s) * theta - 4.0 * n4) / (t2 * t2 * t2)};
    }
    default:
      throw std::logic_error("seriesCoeff: only c(2), c(3), c(4) have closed forms here");
  }
}

/// J_m(phi) a and, optionally, its Jacobian w.r.t. phi:
///   J_m a = a/m! + cA phi x a + cB phi x (phi x a),  cA = c(m+1), cB = c(m+2)
///   d/dphi = -cA [a]x + (phi x a)(cA'/theta) phi^T
///            + cB ((phi.a) I + phi a^T - 2 a phi^T) + (phi x (phi x a))(cB'/theta) phi^T
Vec3 seriesTimes(int m, const Vec3& phi, const Vec3& a, Mat3* d_d_phi) {
  const double theta = phi.norm();
  const Coeff cA = seriesCoeff(m + 1, theta);
  const Coeff cB = seriesCoeff(m + 2, theta);
  const Vec3 pxa = phi.cross(a);
  const Vec3 pxpxa = phi.cross(pxa);
  if (d_d_phi != nullptr) {
    *d_d_phi = -cA.value * skew(a) + cA.deriv_over_theta * pxa * phi.transpose() +
               cB.value * (phi.dot(a) * Mat3::Identity() + phi * a.transpose() - 2.0 * a * phi.transpose()) +
               cB.deriv_over_theta * pxpxa * phi.transpose();
  }
  return a * kInvFactorial.v[m] + cA.value * pxa + cB.value * pxpxa;
}

/// J_m(phi) as a matrix.
Mat3 seriesMatrix(int m, const Vec3& phi) {
  const double theta = phi.norm();
  const Mat3 K = skew(phi);
  return Mat3::Identity() * kInvFactorial.v[m] + seriesCoeff(m + 1, theta).value * K +
         seriesCoeff(m + 2, theta).value * K * K;
}

ImuSample lerp(const ImuSample& s0, const ImuSample& s1, TimeNs t_ns) {
  const double u = static_cast<double>(t_ns - s0.t_ns) / static_cast<double>(s1.t_ns - s0.t_ns);
  ImuSample s;
  s.t_ns = t_ns;
  s.w_m = (1.0 - u) * s0.w_m + u * s1.w_m;
  s.a_m = (1.0 - u) * s0.a_m + u * s1.a_m;
  return s;
}

/// The sample value at t_ns: interpolated between the neighbours, or the
/// nearest sample held outside the data. `upper` = first sample after t_ns.
ImuSample sampleAt(const std::vector<ImuSample>& samples, std::size_t upper, TimeNs t_ns) {
  ImuSample s;
  if (upper == 0) {
    s = samples.front();
  } else if (upper == samples.size()) {
    s = samples.back();
  } else {
    return lerp(samples[upper - 1], samples[upper], t_ns);
  }
  s.t_ns = t_ns;
  return s;
}

/// Calls step(w_m, a_m, dt_s, gap_s) for every step of [t0, t1]: the averaged
/// raw readings of consecutive knots (t0, the samples strictly inside, t1),
/// and the length of the data gap the step lies in (PropagationReport::max_gap_s).
template <typename StepFn>
PropagationReport forEachStep(const std::vector<ImuSample>& samples, TimeNs t0_ns, TimeNs t1_ns, StepFn&& step) {
  if (samples.empty()) throw std::invalid_argument("ImuPropagator: no IMU samples");
  if (t1_ns < t0_ns) throw std::invalid_argument("ImuPropagator: t1 before t0");
  PropagationReport report;
  // O(samples) comparisons, no allocation: cheap next to the integration.
  const auto not_after = [](const ImuSample& a, const ImuSample& b) { return b.t_ns <= a.t_ns; };
  if (std::adjacent_find(samples.begin(), samples.end(), not_after) != samples.end()) {
    throw std::invalid_argument("ImuPropagator: IMU samples not strictly increasing in time");
  }
  if (t1_ns == t0_ns) return report;
  // Data coverage: the parts of [t0, t1] before the first or after the last sample.
  report.uncovered_ns = std::max<TimeNs>(0, std::min(samples.front().t_ns, t1_ns) - t0_ns) +
                        std::max<TimeNs>(0, t1_ns - std::max(samples.back().t_ns, t0_ns));

  auto first_after = [&](TimeNs t) {
    return static_cast<std::size_t>(
        std::upper_bound(samples.begin(), samples.end(), t,
                         [](TimeNs tt, const ImuSample& s) { return tt < s.t_ns; }) -
        samples.begin());
  };
  // The step [a, b] lies between samples[upper - 1] and samples[upper]
  // (upper = first sample after a): inside the data the gap is their
  // spacing; outside it, the time the nearest sample is held for.
  auto do_step = [&](const ImuSample& a, const ImuSample& b, std::size_t upper) {
    if (b.t_ns <= a.t_ns) return;
    const double dt = toSeconds(b.t_ns - a.t_ns);
    TimeNs gap_ns = 0, gap_begin_ns = 0;
    bool closed = true;
    if (upper == 0) {
      gap_ns = samples.front().t_ns - a.t_ns;
      gap_begin_ns = a.t_ns;
    } else if (upper == samples.size()) {
      gap_ns = b.t_ns - samples.back().t_ns;
      gap_begin_ns = samples.back().t_ns;
      closed = false;
    } else {
      gap_ns = samples[upper].t_ns - samples[upper - 1].t_ns;
      gap_begin_ns = samples[upper - 1].t_ns;
    }
    const double gap_s = toSeconds(gap_ns);
    step(Vec3(0.5 * (a.w_m + b.w_m)), Vec3(0.5 * (a.a_m + b.a_m)), dt, gap_s);
    ++report.num_steps;
    report.max_step_s = std::max(report.max_step_s, dt);
    if (gap_s > report.max_gap_s) {
      report.max_gap_s = gap_s;
      report.gap_begin_ns = gap_begin_ns;
      report.gap_closed = closed;
    }
  };

  std::size_t i = first_after(t0_ns);
  ImuSample prev = sampleAt(samples, i, t0_ns);
  for (; i < samples.size() && samples[i].t_ns < t1_ns; ++i) {
    do_step(prev, samples[i], i);
    prev = samples[i];
  }
  do_step(prev, sampleAt(samples, i, t1_ns), i);
  return report;
}

void requireNonNegative(double v, const char* name) {
  if (!std::isfinite(v) || v < 0.0) {
    throw std::invalid_argument(std::string("ImuPropagator: ") + name + " must be finite and >= 0");
  }
}

}  // namespace

ImuSample imuSampleAt(const std::vector<ImuSample>& samples, TimeNs t_ns) {
  if (samples.empty()) throw std::invalid_argument("imuSampleAt: no samples");
  const auto upper = std::upper_bound(samples.begin(), samples.end(), t_ns,
                                      [](TimeNs t, const ImuSample& s) { return t < s.t_ns; });
  return sampleAt(samples, static_cast<std::size_t>(upper - samples.begin()), t_ns);
}

ImuState integrateImuStep(const ImuState& x0, const Vec3& w_hat, const Vec3& a_hat, double dt_s, const Vec3& g_G) {
  const Vec3 phi = w_hat * dt_s;
  ImuState x1 = x0;
  x1.R_G_I = x0.R_G_I * Exp(phi);
  x1.v_G_I = x0.v_G_I + g_G * dt_s + x0.R_G_I * (dt_s * seriesTimes(1, phi, a_hat, nullptr));
  x1.p_G_I = x0.p_G_I + x0.v_G_I * dt_s + 0.5 * g_G * dt_s * dt_s +
             x0.R_G_I * (dt_s * dt_s * seriesTimes(2, phi, a_hat, nullptr));
  return x1;
}

Mat15 imuStepTransition(const ImuState& x0_lin, const ImuState& x1, const Vec3& w_hat, const Vec3& a_hat,
                        double dt_s, const Vec3& g_G) {
  const double dt = dt_s;
  const Vec3 phi = w_hat * dt;
  const Mat3& R0 = x0_lin.R_G_I;
  Mat3 dJ1a_dphi, dJ2a_dphi;
  seriesTimes(1, phi, a_hat, &dJ1a_dphi);
  seriesTimes(2, phi, a_hat, &dJ2a_dphi);

  constexpr int T = ImuErr::kTheta, P = ImuErr::kPos, V = ImuErr::kVel, BG = ImuErr::kBg, BA = ImuErr::kBa;
  Mat15 Phi = Mat15::Identity();
  Phi.block<3, 3>(T, T) = x1.R_G_I.transpose() * R0;
  Phi.block<3, 3>(T, BG) = -rightJacobian(phi) * dt;

  Phi.block<3, 3>(P, T) = -skew(x1.p_G_I - x0_lin.p_G_I - x0_lin.v_G_I * dt - 0.5 * g_G * dt * dt) * R0;
  Phi.block<3, 3>(P, V) = Mat3::Identity() * dt;
  Phi.block<3, 3>(P, BG) = -R0 * dJ2a_dphi * (dt * dt * dt);
  Phi.block<3, 3>(P, BA) = -R0 * seriesMatrix(2, phi) * (dt * dt);

  Phi.block<3, 3>(V, T) = -skew(x1.v_G_I - x0_lin.v_G_I - g_G * dt) * R0;
  Phi.block<3, 3>(V, BG) = -R0 * dJ1a_dphi * (dt * dt);
  Phi.block<3, 3>(V, BA) = -R0 * seriesMatrix(1, phi) * dt;
  return Phi;
}

Mat15 imuStepNoise(const Mat15& Phi_step, double dt_s, const ImuNoise& noise) {
  Mat15 Qd = Mat15::Zero();
  if (dt_s <= 0.0) return Qd;
  constexpr int kNav = 9;  // theta, p, v: the rows the white noises reach within the step
  const Eigen::Matrix<double, kNav, 3> G_g = Phi_step.block<kNav, 3>(0, ImuErr::kBg);
  const Eigen::Matrix<double, kNav, 3> G_a = Phi_step.block<kNav, 3>(0, ImuErr::kBa);
  const double q_g = noise.sigma_gyro * noise.sigma_gyro / dt_s;
  const double q_a = noise.sigma_accel * noise.sigma_accel / dt_s;
  Qd.topLeftCorner<kNav, kNav>() = q_g * G_g * G_g.transpose() + q_a * G_a * G_a.transpose();
  const double q_wg = noise.sigma_gyro_bias * noise.sigma_gyro_bias * dt_s;
  const double q_wa = noise.sigma_accel_bias * noise.sigma_accel_bias * dt_s;
  Qd.block<3, 3>(ImuErr::kBg, ImuErr::kBg).diagonal().setConstant(q_wg);
  Qd.block<3, 3>(ImuErr::kBa, ImuErr::kBa).diagonal().setConstant(q_wa);
  return Qd;
}

ImuPropagator::ImuPropagator(const PropagatorParams& params)
    : params_(params), g_G_(0.0, 0.0, -params.gravity_magnitude) {
  requireNonNegative(params.noise.sigma_gyro, "noise.sigma_gyro");
  requireNonNegative(params.noise.sigma_accel, "noise.sigma_accel");
  requireNonNegative(params.noise.sigma_gyro_bias, "noise.sigma_gyro_bias");
  requireNonNegative(params.noise.sigma_accel_bias, "noise.sigma_accel_bias");
  requireNonNegative(params.gap.sigma_gyro, "gap.sigma_gyro");
  requireNonNegative(params.gap.sigma_accel, "gap.sigma_accel");
  if (!std::isfinite(params.gap.max_gap_s) || params.gap.max_gap_s <= 0.0) {
    throw std::invalid_argument("ImuPropagator: gap.max_gap_s must be positive");
  }
  for (int i = 0; i < 5; ++i) requireNonNegative(params.sigma_xi_rw(i), "sigma_xi_rw");
  if (!std::isfinite(params.gravity_magnitude) || params.gravity_magnitude <= 0.0) {
    throw std::invalid_argument("ImuPropagator: gravity_magnitude must be positive");
  }
}

void ImuPropagator::setMaxGapS(double max_gap_s) {
  if (!std::isfinite(max_gap_s) || max_gap_s <= 0.0)
    throw std::invalid_argument("ImuPropagator: gap.max_gap_s must be positive");
  params_.gap.max_gap_s = max_gap_s;
}

ImuPropagation ImuPropagator::propagateImu(const ImuState& x0, const ImuState& x0_fej,
                                           const std::vector<ImuSample>& samples, TimeNs t0_ns,
                                           TimeNs t1_ns) const {
  ImuPropagation out;
  out.imu = x0;
  // The linearization point of each step's start: the first estimate for the
  // first step (FEJ), then the propagated mean, which is the next step's
  // first estimate as no update happens inside the interval.
  ImuState x_lin = params_.use_fej ? x0_fej : x0;
  double gap_inflated_s = 0.0;
  out.report = forEachStep(samples, t0_ns, t1_ns, [&](const Vec3& w_m, const Vec3& a_m, double dt, double gap_s) {
    const Vec3 w_hat = w_m - out.imu.b_g;
    const Vec3 a_hat = a_m - out.imu.b_a;
    const ImuState x1 = integrateImuStep(out.imu, w_hat, a_hat, dt, g_G_);
    const Mat15 Phi_k = imuStepTransition(x_lin, x1, w_hat, a_hat, dt, g_G_);
    Mat15 Qd_k = imuStepNoise(Phi_k, dt, params_.noise);
    if (gap_s > params_.gap.max_gap_s) {
      // Readings bridged, not measured: white noise of density sigma^2 L
      // (ImuGapNoise), entering like the sensor noise.
      ImuNoise bridged;
      bridged.sigma_gyro = params_.gap.sigma_gyro * std::sqrt(gap_s);
      bridged.sigma_accel = params_.gap.sigma_accel * std::sqrt(gap_s);
      bridged.sigma_gyro_bias = 0.0;
      bridged.sigma_accel_bias = 0.0;
      Qd_k += imuStepNoise(Phi_k, dt, bridged);
      gap_inflated_s += dt;
    }
    out.Qd = Phi_k * out.Qd * Phi_k.transpose() + Qd_k;
    out.Phi = Phi_k * out.Phi;
    out.imu = x1;
    x_lin = x1;
  });
  out.report.gap_inflated_s = gap_inflated_s;
  return out;
}

ImuState ImuPropagator::predictMean(const ImuState& x0, const std::vector<ImuSample>& samples, TimeNs t0_ns,
                                    TimeNs t1_ns) const {
  ImuState x = x0;
  forEachStep(samples, t0_ns, t1_ns, [&](const Vec3& w_m, const Vec3& a_m, double dt, double /*gap_s*/) {
    x = integrateImuStep(x, w_m - x.b_g, a_m - x.b_a, dt, g_G_);
  });
  return x;
}

PropagationReport ImuPropagator::propagate(State& state, const std::vector<ImuSample>& samples,
                                           TimeNs t1_ns) const {
  const TimeNs t0_ns = state.timeNs();
  const ImuPropagation prop = propagateImu(state.imu(), state.imuFej(), samples, t0_ns, t1_ns);
  const double dt = toSeconds(t1_ns - t0_ns);
  const Vec5 Qd_xi = params_.sigma_xi_rw.cwiseAbs2() * dt;
  state.applyImuPropagation(t1_ns, prop.imu, prop.Phi, prop.Qd, Qd_xi);
  return prop.report;
}

}  // namespace skidvio
