#include "tools/doctor/imu_forward_axis.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "tools/doctor/uniform_signal.h"

namespace skidvio {
namespace {

constexpr double kGridHz = 20.0;
constexpr double kMaxGapS = 0.5;

}  // namespace

ForwardAxisEstimate estimateForwardAxis(const std::vector<ImuSample>& imu, const std::vector<WheelSample>& wheels,
                                        const Vec3& up_I, double wheel_time_offset_s, double smoothing_s) {
  ForwardAxisEstimate estimate;
  if (imu.size() < 10 || wheels.size() < 10) return estimate;
  const TimeNs t_ref = imu.front().t_ns;
  std::vector<double> t_imu, t_wheel, speed, yaw_rate;
  std::array<std::vector<double>, 3> accel_I;
  for (const ImuSample& s : imu) {
    t_imu.push_back(toSeconds(s.t_ns - t_ref));
    yaw_rate.push_back(up_I.dot(s.w_m));
    const Vec3 horizontal = s.a_m - up_I * up_I.dot(s.a_m);
    for (int k = 0; k < 3; ++k) accel_I[static_cast<std::size_t>(k)].push_back(horizontal[k]);
  }
  for (const WheelSample& s : wheels) {
    t_wheel.push_back(toSeconds(s.t_ns - t_ref) + wheel_time_offset_s);
    speed.push_back(0.5 * (s.v_left + s.v_right));
  }
  const double t0 = std::max(t_imu.front(), t_wheel.front());
  const double t1 = std::min(t_imu.back(), t_wheel.back());
  if (t1 - t0 < 5.0) return estimate;
  const double dt = 1.0 / kGridHz;
  const auto count = static_cast<std::size_t>((t1 - t0) * kGridHz) + 1;
  const int window = static_cast<int>(std::lround(std::max(0.5, smoothing_s) * kGridHz)) | 1;
  const auto smoothed = [&](const std::vector<double>& t, const std::vector<double>& v) {
    return centredMovingAverage(resampleLinear(t, v, t0, dt, count, kMaxGapS).values, window);
  };
  const std::vector<double> v = smoothed(t_wheel, speed);
  const std::vector<double> w = smoothed(t_imu, yaw_rate);
  std::array<std::vector<double>, 3> a;
  for (std::size_t k = 0; k < 3; ++k) a[k] = smoothed(t_imu, accel_I[k]);

  // Regressors: the forward acceleration dv/dt (central differences) and the
  // centripetal v w along O's y, which would otherwise leak into the fit
  // when turns and speed changes come together.
  struct Row {
    Vec2 x;
    Vec3 a;
  };
  std::vector<Row> rows;
  Vec2 mean_x = Vec2::Zero();
  Vec3 mean_a = Vec3::Zero();
  for (std::size_t i = 1; i + 1 < count; ++i) {
    const Row row{Vec2((v[i + 1] - v[i - 1]) / (2.0 * dt), v[i] * w[i]), Vec3(a[0][i], a[1][i], a[2][i])};
    if (!row.x.allFinite() || !row.a.allFinite()) continue;
    rows.push_back(row);
    mean_x += row.x;
    mean_a += row.a;
  }
  if (rows.size() < 20) return estimate;
  const double n = static_cast<double>(rows.size());
  mean_x /= n;
  mean_a /= n;
  Mat2 xx = Mat2::Zero();
  Eigen::Matrix<double, 2, 3> xa = Eigen::Matrix<double, 2, 3>::Zero();
  for (const Row& row : rows) {
    const Vec2 x = row.x - mean_x;
    xx += x * x.transpose();
    xa += x * (row.a - mean_a).transpose();
  }
  if (xx(0, 0) <= 0.0 || std::abs(xx.determinant()) <= 1e-12 * xx(0, 0) * xx(1, 1)) return estimate;
  const Vec3 c_forward = (xx.inverse() * xa).row(0).transpose();
  if (c_forward.norm() <= 0.0) return estimate;
  estimate.wheel_accel_std = std::sqrt(xx(0, 0) / n);
  estimate.forward_I = c_forward.normalized();
  double saa = 0.0, sad = 0.0;
  for (const Row& row : rows) {
    const double along = estimate.forward_I.dot(row.a - mean_a);
    saa += along * along;
    sad += along * (row.x.x() - mean_x.x());
  }
  estimate.correlation = saa > 0.0 ? sad / std::sqrt(saa * xx(0, 0)) : 0.0;
  estimate.valid = true;
  return estimate;
}

}  // namespace skidvio
