#include <catch2/catch.hpp>

#include <random>

#include "filter/initializer.h"

using namespace skidvio;

namespace {

const Vec3 kUpG(0.0, 0.0, 9.81);

Pose testT_I_O() { return Pose(Exp(Vec3(0.05, -0.02, 0.3)), Vec3(0.1, -0.05, -0.25)); }

double yawOf(const Mat3& R) { return std::atan2(R(1, 0), R(0, 0)); }

Xi testXi() {
  Xi xi;
  xi << 0.02, 0.3, -0.28, 0.95, 0.9;
  return xi;
}

// IMU samples of a robot whose odometer frame has attitude R_G_O and moves
// with constant body velocity v_O and yaw rate w (planar), with biases.
std::vector<ImuSample> imuWindow(const Mat3& R_G_O, const Vec3& v_O, double w, const Vec3& b_g, const Vec3& b_a,
                                 double noise, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, noise);
  const Pose T_I_O = testT_I_O();
  const Mat3 R_I_O = T_I_O.R;
  const Vec3 w_O(0.0, 0.0, w);
  // Specific force of O in O: centripetal acceleration minus gravity. (The IMU
  // sits at p_I_O from O: its own centripetal term is included.)
  const Vec3 p_O_I = -(R_I_O.transpose() * T_I_O.p);
  const Vec3 a_I_in_O = w_O.cross(v_O) + w_O.cross(w_O.cross(p_O_I));
  const Vec3 f_O = a_I_in_O + R_G_O.transpose() * kUpG;
  std::vector<ImuSample> out;
  for (int i = 0; i < 200; ++i) {
    ImuSample s;
    s.t_ns = fromSeconds(i * 0.005);
    s.w_m = R_I_O * w_O + b_g + Vec3(n(rng), n(rng), n(rng));
    s.a_m = R_I_O * f_O + b_a + Vec3(n(rng), n(rng), n(rng)) * 10.0;
    out.push_back(s);
  }
  return out;
}

std::vector<WheelSample> wheelWindow(double o_l, double o_r) {
  std::vector<WheelSample> out;
  for (int i = 0; i <= 100; ++i) out.push_back({fromSeconds(i * 0.01), o_l, o_r});
  return out;
}

}  // namespace

TEST_CASE("zero-yaw attitude from the up direction", "[init]") {
  for (const Vec3& up : {Vec3(0, 0, 1), Vec3(0.1, -0.2, 1.0), Vec3(-0.3, 0.25, 0.9)}) {
    const Mat3 R = zeroYawAttitudeFromUp(up);
    CHECK((R.transpose() * Vec3::UnitZ() - up.normalized()).norm() < 1e-12);
    CHECK(yawOf(R) == Approx(0.0).margin(1e-12));
    CHECK((R * R.transpose() - Mat3::Identity()).norm() < 1e-12);
  }
}

TEST_CASE("still detector separates still from moving windows", "[init]") {
  std::mt19937_64 rng(1);
  const Mat3 R_G_O = Exp(Vec3(0.05, -0.03, 0.0));
  const auto still_imu = imuWindow(R_G_O, Vec3::Zero(), 0.0, Vec3(0.01, -0.02, 0.005), Vec3::Zero(), 1e-3, rng);
  StillDetectorOptions options;
  CHECK(detectStill(still_imu, wheelWindow(0.0, 0.0), options).still);
  const StillStats rolling = detectStill(still_imu, wheelWindow(0.1, 0.1), options);
  CHECK_FALSE(rolling.still);
  CHECK(rolling.max_wheel_speed == Approx(0.1));
  // A gyro bias alone is not motion; a turning IMU sample is.
  auto turning = still_imu;
  turning[100].w_m.z() += 0.2;
  CHECK_FALSE(detectStill(turning, wheelWindow(0.0, 0.0), options).still);
  CHECK_FALSE(detectStill({}, wheelWindow(0.0, 0.0), options).still);
}

TEST_CASE("still detector catches a start of motion that the window means miss", "[init]") {
  std::mt19937_64 rng(2);
  const auto still_imu = imuWindow(Mat3::Identity(), Vec3::Zero(), 0.0, Vec3::Zero(), Vec3::Zero(), 1e-3, rng);
  // Wheels: zero, then a ramp to 0.15 m/s over the last 0.12 s. Window mean
  // ~0.009 m/s (under 0.02), trailing 0.1 s mean ~0.09 m/s.
  auto starting = wheelWindow(0.0, 0.0);
  for (WheelSample& w : starting) {
    const double t = toSeconds(w.t_ns);
    if (t > 0.88) w.v_left = w.v_right = 0.15 * (t - 0.88) / 0.12;
  }
  StillDetectorOptions window_only;
  window_only.recent_s = 0.0;
  REQUIRE(detectStill(still_imu, starting, window_only).still);  // what the window means alone say
  StillDetectorOptions options;
  const StillStats rolling = detectStill(still_imu, starting, options);
  CHECK_FALSE(rolling.still);
  CHECK(rolling.recent_wheel_speed > 0.08);

  // IMU: 0.3 m/s^2 forward in the last 0.1 s (|a_m| changes by only 5 mm/s^2).
  auto accelerating = still_imu;
  for (ImuSample& m : accelerating)
    if (toSeconds(m.t_ns) >= 0.9) m.a_m += testT_I_O().R * Vec3(0.3, 0.0, 0.0);
  REQUIRE(detectStill(accelerating, wheelWindow(0.0, 0.0), window_only).still);
  const StillStats pushing = detectStill(accelerating, wheelWindow(0.0, 0.0), options);
  CHECK_FALSE(pushing.still);
  CHECK(pushing.recent_accel_change == Approx(0.3 * 0.9).epsilon(0.05));

  // Noise at rest (encoders 0.05 m/s per sample, as the simulator) stays still.
  std::normal_distribution<double> encoder(0.0, 0.05);
  int still_windows = 0;
  for (int k = 0; k < 200; ++k) {
    auto noisy = wheelWindow(0.0, 0.0);
    for (WheelSample& w : noisy) {
      w.v_left += encoder(rng);
      w.v_right += encoder(rng);
    }
    options.max_wheel_speed = 0.02;
    if (detectStill(still_imu, noisy, options).still) ++still_windows;
  }
  CHECK(still_windows >= 190);
}

TEST_CASE("static initialization: gravity-aligned, yaw zero, gyro bias, O at the origin", "[init]") {
  std::mt19937_64 rng(7);
  const Mat3 R_G_O_true = zeroYawAttitudeFromUp(Vec3(0.08, -0.12, 1.0));  // standing on a slope
  const Vec3 b_g(0.01, -0.02, 0.005);
  const auto imu = imuWindow(R_G_O_true, Vec3::Zero(), 0.0, b_g, Vec3::Zero(), 1e-3, rng);
  const Pose T_I_O = testT_I_O();
  const InitialState init = initializeState(imu, wheelWindow(0.0, 0.0), T_I_O, testXi(), InitializerOptions());
  REQUIRE_FALSE(init.from_motion);
  const Mat3 R_G_O = init.imu.R_G_I * T_I_O.R;
  CHECK(Log(Mat3(R_G_O.transpose() * R_G_O_true)).norm() < 1e-3);
  CHECK(yawOf(R_G_O) == Approx(0.0).margin(1e-12));
  CHECK((init.imu.p_G_I + init.imu.R_G_I * T_I_O.p).norm() < 1e-12);  // p_G_O = 0
  CHECK(init.imu.v_G_I.norm() == 0.0);
  CHECK((init.imu.b_g - b_g).norm() < 5e-4);
  CHECK(init.t_ns == imu.back().t_ns);
  // Covariance: symmetric, positive, yaw (about O's z) tight.
  CHECK((init.P - init.P.transpose()).norm() < 1e-15);
  const Vec3 z_I = T_I_O.R * Vec3::UnitZ();
  CHECK(z_I.dot(init.P.block<3, 3>(0, 0) * z_I) == Approx(1e-8).epsilon(1e-6));
}

TEST_CASE("initialization in motion uses the wheels for velocity and removes the centripetal acceleration", "[init]") {
  std::mt19937_64 rng(9);
  const Xi xi = testXi();
  const double o_l = 0.6, o_r = 0.9;
  const PlanarVelocity vel = icrVelocity(xi, o_l, o_r);
  const Mat3 R_G_O_true = zeroYawAttitudeFromUp(Vec3(-0.05, 0.07, 1.0));
  const Vec3 v_O(vel(0), vel(1), 0.0);
  const auto imu = imuWindow(R_G_O_true, v_O, vel(2), Vec3::Zero(), Vec3::Zero(), 1e-4, rng);
  const Pose T_I_O = testT_I_O();
  const InitialState init = initializeState(imu, wheelWindow(o_l, o_r), T_I_O, xi, InitializerOptions());
  REQUIRE(init.from_motion);
  const Mat3 R_G_O = init.imu.R_G_I * T_I_O.R;
  // The IMU's own lever-arm centripetal term is not modelled: a few mrad.
  CHECK(Log(Mat3(R_G_O.transpose() * R_G_O_true)).norm() < 5e-3);
  CHECK(yawOf(R_G_O) == Approx(0.0).margin(1e-12));
  // v_G_O from the wheels, and v_G_I = v_G_O - R_G_I (w_I x p_I_O).
  const Vec3 v_G_O = init.imu.v_G_I + init.imu.R_G_I * (T_I_O.R * Vec3(0, 0, vel(2))).cross(T_I_O.p);
  CHECK((v_G_O - R_G_O * v_O).norm() < 1e-12);
  CHECK(init.P(ImuErr::kVel, ImuErr::kVel) == Approx(0.01));
}
