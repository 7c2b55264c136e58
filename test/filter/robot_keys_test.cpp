// The robot's config keys (imu, wheels, kinematics, camera, T_I_O) from the
// YAML to the filter piece that uses them: each changed key changes that
// piece's output, and only in the way docs/config.md says
// (docs/config_audit.md lists every key and its test).
#include <catch2/catch.hpp>

#include <vector>

#include "core/error.h"
#include "filter/estimator.h"
#include "filter/imu_propagator.h"
#include "filter/state.h"
#include "support/filter_config.h"

using namespace skidvio;
using skidvio::test::filterConfigWith;

namespace {

// One second at rest at 200 Hz: no rotation, the specific force of gravity.
std::vector<ImuSample> restingImu(double specific_force = 9.81) {
  std::vector<ImuSample> samples;
  for (int i = 0; i <= 200; ++i) samples.push_back({i * 5'000'000LL, Vec3::Zero(), Vec3(0.0, 0.0, specific_force)});
  return samples;
}

// The discrete IMU noise of that second, with the config's keys.
Mat15 restingNoise(const std::vector<std::string>& overrides) {
  const ImuPropagator propagator(filterConfigWith(overrides).filter.propagation);
  const ImuState x;
  return propagator.propagateImu(x, x, restingImu(), 0, fromSeconds(1.0)).Qd;
}

double blockTrace(const Mat15& Q, int offset) { return Q.block<3, 3>(offset, offset).trace(); }

}  // namespace

TEST_CASE("imu noise keys: each density and random walk scales its own block of the propagation noise",
          "[config][keys][propagation]") {
  const Mat15 base = restingNoise({});
  // Doubling a white-noise density adds 3 x its variance per second on each
  // of the 3 axes it drives (the bias walks add the rest) and leaves the
  // blocks it does not drive alone.
  const double sigma_g = 1.2217e-4, sigma_a = 1.7652e-3;  // config/sim_robot.yaml
  const Mat15 gyro = restingNoise({"imu.gyroscope_noise_density=2.4434e-4"});
  CHECK(blockTrace(gyro, ImuErr::kTheta) - blockTrace(base, ImuErr::kTheta) ==
        Approx(9.0 * sigma_g * sigma_g).epsilon(1e-6));
  CHECK(blockTrace(gyro, ImuErr::kBg) == blockTrace(base, ImuErr::kBg));
  CHECK(blockTrace(gyro, ImuErr::kBa) == blockTrace(base, ImuErr::kBa));

  const Mat15 accel = restingNoise({"imu.accelerometer_noise_density=3.5304e-3"});
  CHECK(blockTrace(accel, ImuErr::kTheta) == blockTrace(base, ImuErr::kTheta));
  CHECK(blockTrace(accel, ImuErr::kVel) - blockTrace(base, ImuErr::kVel) ==
        Approx(9.0 * sigma_a * sigma_a).epsilon(1e-6));

  const Mat15 gyro_walk = restingNoise({"imu.gyroscope_random_walk=4e-5"});
  CHECK(blockTrace(gyro_walk, ImuErr::kBg) == Approx(4.0 * blockTrace(base, ImuErr::kBg)).epsilon(1e-9));
  CHECK(blockTrace(gyro_walk, ImuErr::kBa) == blockTrace(base, ImuErr::kBa));

  const Mat15 accel_walk = restingNoise({"imu.accelerometer_random_walk=6e-3"});
  CHECK(blockTrace(accel_walk, ImuErr::kBa) == Approx(4.0 * blockTrace(base, ImuErr::kBa)).epsilon(1e-9));
  CHECK(blockTrace(accel_walk, ImuErr::kBg) == blockTrace(base, ImuErr::kBg));
  // Per second: sigma^2 on each axis of the bias (3 axes in the trace).
  CHECK(blockTrace(accel_walk, ImuErr::kBa) == Approx(3.0 * 6e-3 * 6e-3).epsilon(1e-9));
}

TEST_CASE("imu.gravity_magnitude is the gravity the IMU is propagated and started against", "[config][keys][propagation]") {
  const ImuState x;
  const std::vector<ImuSample> samples = restingImu(9.81);
  for (const double g : {9.81, 9.75}) {
    const test::FilterConfig c = filterConfigWith({"imu.gravity_magnitude=" + std::to_string(g)});
    const ImuState end = ImuPropagator(c.filter.propagation).predictMean(x, samples, 0, fromSeconds(1.0));
    INFO("gravity " << g);
    // A specific force of 9.81 m/s^2 up against a weaker gravity lifts the IMU.
    CHECK(end.v_G_I.z() == Approx(9.81 - g).margin(1e-9));
    CHECK(c.filter.initialization.gravity == g);  // the start refuses accelerometers far from it
  }
}

TEST_CASE("kinematics.xi_random_walk: xi's variance grows by its square per second, zero holds xi", "[config][keys][propagation]") {
  auto xiVarianceGrowth = [](const std::vector<std::string>& overrides) {
    const test::FilterConfig c = filterConfigWith(overrides);
    StateInit init;
    init.P_imu = Mat15::Identity() * 1e-4;
    init.xi = c.filter.kinematics.xi_prior;
    init.P_xi = Mat5::Identity() * 1e-4;
    State state(init);
    ImuPropagator(c.filter.propagation).propagate(state, restingImu(), fromSeconds(1.0));
    return Vec5(state.covarianceOf({State::xiBlock()}).diagonal().array() - 1e-4);
  };
  const Vec5 walk = xiVarianceGrowth({"kinematics.xi_random_walk=[0.01,0.02,0.03,0.04,0.05]"});
  for (int i = 0; i < 5; ++i) CHECK(walk(i) == Approx(0.0001 * (i + 1) * (i + 1)).epsilon(1e-6));
  CHECK(xiVarianceGrowth({"kinematics.xi_random_walk=[0,0,0,0,0]"}).cwiseAbs().maxCoeff() < 1e-18);
}

TEST_CASE("imu.rate_hz and wheels.rate_hz are the spacings the data limits start from", "[config][keys][sampling]") {
  for (const auto& [imu_hz, wheel_hz] : {std::pair<int, int>{200, 100}, {50, 20}}) {
    const test::FilterConfig c =
        filterConfigWith({"imu.rate_hz=" + std::to_string(imu_hz), "wheels.rate_hz=" + std::to_string(wheel_hz)});
    const Estimator estimator(c.filter, calibrationFromRobot(c.base.robot));
    // Before the data has shown its own spacing (core/sample_spacing.h).
    CHECK(estimator.imuSpacingS() == Approx(1.0 / imu_hz));
    CHECK(estimator.wheelSpacingS() == Approx(1.0 / wheel_hz));
  }
}

TEST_CASE("camera keys: intrinsics, distortion, resolution and T_cam_imu make the estimator's camera", "[config][keys][camera]") {
  const Vec3 p_C(0.8, -0.5, 2.0);  // x = 0.4, y = -0.25: far enough out for the lens to matter
  auto pixel = [&](const std::vector<std::string>& overrides) {
    const Calibration calib = calibrationFromRobot(filterConfigWith(overrides).base.robot);
    return *calib.camera->project(p_C);
  };
  const std::string no_distortion = "camera.distortion_coeffs=[0,0,0,0]";
  // Pinhole: u = fu x / z + pu.
  const Vec2 pinhole = pixel({no_distortion});
  CHECK(pinhole.x() == Approx(380.0 * 0.4 + 319.5));
  CHECK(pinhole.y() == Approx(380.0 * -0.25 + 199.5));
  const Vec2 other = pixel({no_distortion, "camera.intrinsics=[400,390,300,210]"});
  CHECK(other.x() == Approx(400.0 * 0.4 + 300.0));
  CHECK(other.y() == Approx(390.0 * -0.25 + 210.0));
  // The shipped radtan coefficients (k1 = -0.12) pull the pixel in.
  const Vec2 radtan = pixel({});
  CHECK((radtan - Vec2(319.5, 199.5)).norm() < (pinhole - Vec2(319.5, 199.5)).norm() - 3.0);
  const Vec2 equidistant = pixel({"camera.distortion_model=equidistant"});
  CHECK((equidistant - radtan).norm() > 0.5);

  const Calibration small = calibrationFromRobot(
      filterConfigWith({"camera.resolution=[320,200]", "camera.intrinsics=[190,190,159.5,99.5]"}).base.robot);
  CHECK(small.camera->width() == 320);
  CHECK(small.camera->height() == 200);

  const Calibration moved = calibrationFromRobot(
      filterConfigWith({"camera.T_cam_imu=[[0,-1,0,0],[0,0,-1,0.1],[1,0,0,-0.5],[0,0,0,1]]"}).base.robot);
  CHECK((moved.T_I_C.p - Vec3(0.5, 0.0, 0.1)).norm() < 1e-12);  // 0.3 m further ahead of the IMU

  CHECK_THROWS_AS(filterConfigWith({"camera.camera_model=omni"}), InputError);  // pinhole is the only projection
}
