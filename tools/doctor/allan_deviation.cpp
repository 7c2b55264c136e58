#include "tools/doctor/allan_deviation.h"

#include <cmath>
#include <limits>

namespace skidvio {

AllanCurve overlappingAllanDeviation(const std::vector<Vec3>& samples, double dt_s, int points_per_decade) {
  AllanCurve curve;
  const std::size_t n = samples.size();
  if (n < 4 || dt_s <= 0.0) return curve;
  // theta_k = sum of the first k samples times dt (the integrated angle or velocity).
  std::vector<Vec3> theta(n + 1, Vec3::Zero());
  for (std::size_t k = 0; k < n; ++k) theta[k + 1] = theta[k] + samples[k] * dt_s;

  const std::size_t m_max = n / 2;
  std::size_t last_m = 0;
  for (int i = 0;; ++i) {
    const auto m = static_cast<std::size_t>(std::floor(std::pow(10.0, static_cast<double>(i) / points_per_decade)));
    if (m > m_max) break;
    if (m == last_m) continue;
    last_m = m;
    const std::size_t terms = n + 1 - 2 * m;
    Vec3 sum = Vec3::Zero();
    for (std::size_t k = 0; k < terms; ++k) {
      const Vec3 d = theta[k + 2 * m] - 2.0 * theta[k + m] + theta[k];
      sum += d.cwiseProduct(d);
    }
    const double tau = static_cast<double>(m) * dt_s;
    curve.tau_s.push_back(tau);
    curve.adev.push_back((sum / (2.0 * tau * tau * static_cast<double>(terms))).cwiseSqrt());
  }
  return curve;
}

double allanLogLogSlope(const AllanCurve& curve, int axis, double tau_min_s, double tau_max_s) {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < curve.tau_s.size(); ++i) {
    if (curve.tau_s[i] < tau_min_s || curve.tau_s[i] > tau_max_s || curve.adev[i][axis] <= 0.0) continue;
    const double x = std::log(curve.tau_s[i]), y = std::log(curve.adev[i][axis]);
    n += 1;
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  const double denominator = n * sxx - sx * sx;
  if (n < 2 || denominator <= 0.0) return std::numeric_limits<double>::quiet_NaN();
  return (n * sxy - sx * sy) / denominator;
}

double allanDeviationAt(const AllanCurve& curve, int axis, double tau_s) {
  for (std::size_t i = 0; i + 1 < curve.tau_s.size(); ++i) {
    if (tau_s < curve.tau_s[i] || tau_s > curve.tau_s[i + 1]) continue;
    const double s = std::log(tau_s / curve.tau_s[i]) / std::log(curve.tau_s[i + 1] / curve.tau_s[i]);
    return std::exp(std::log(curve.adev[i][axis]) + s * std::log(curve.adev[i + 1][axis] / curve.adev[i][axis]));
  }
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace skidvio
