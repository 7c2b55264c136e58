// The skidvio config file (core/config_file.h, core/robot_config.h): the
// shipped configs, defaults, Kalibr's T_cam_imu convention and the
// write -> load round trip.
#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "config_test_support.h"
#include "core/config_file.h"
#include "core/so3.h"
#include "support/temp_dir.h"

using namespace skidvio;
using skidvio::test::insertAfter;
using skidvio::test::minimalConfig;
using skidvio::test::replaceLine;

namespace {

std::string sourceDir() { return SKIDVIO_SOURCE_DIR; }

void requirePoseNear(const Pose& a, const Pose& b, double tol) {
  INFO("R a =\n" << a.R << "\nR b =\n" << b.R << "\np a = " << a.p.transpose() << ", p b = " << b.p.transpose());
  REQUIRE((a.R - b.R).cwiseAbs().maxCoeff() <= tol);
  REQUIRE((a.p - b.p).cwiseAbs().maxCoeff() <= tol);
}

/// Every field equal; transforms to `pose_tol` (T_cam_imu is inverted on the way).
void requireSameConfig(const SkidvioConfig& a, const SkidvioConfig& b, double pose_tol) {
  const RobotConfig& ra = a.robot;
  const RobotConfig& rb = b.robot;
  CHECK(ra.imu.rate_hz == rb.imu.rate_hz);
  CHECK(ra.imu.gyroscope_noise_density == rb.imu.gyroscope_noise_density);
  CHECK(ra.imu.gyroscope_random_walk == rb.imu.gyroscope_random_walk);
  CHECK(ra.imu.accelerometer_noise_density == rb.imu.accelerometer_noise_density);
  CHECK(ra.imu.accelerometer_random_walk == rb.imu.accelerometer_random_walk);
  CHECK(ra.imu.gravity_magnitude == rb.imu.gravity_magnitude);
  CHECK(ra.wheels.rate_hz == rb.wheels.rate_hz);
  CHECK(ra.wheels.speed_noise_density == rb.wheels.speed_noise_density);
  CHECK(ra.kinematics.track_width == rb.kinematics.track_width);
  CHECK(ra.kinematics.wheel_radius == rb.kinematics.wheel_radius);
  CHECK(ra.kinematics.xi_prior == rb.kinematics.xi_prior);
  CHECK(ra.kinematics.xi_prior_sigma == rb.kinematics.xi_prior_sigma);
  CHECK(ra.kinematics.xi_random_walk == rb.kinematics.xi_random_walk);
  const CameraIntrinsics& ia = ra.camera.intrinsics;
  const CameraIntrinsics& ib = rb.camera.intrinsics;
  CHECK(ia.distortion == ib.distortion);
  CHECK(ia.fx == ib.fx);
  CHECK(ia.fy == ib.fy);
  CHECK(ia.cx == ib.cx);
  CHECK(ia.cy == ib.cy);
  CHECK(ia.distortion_coeffs == ib.distortion_coeffs);
  CHECK(ia.width == ib.width);
  CHECK(ia.height == ib.height);
  CHECK(ra.camera.rate_hz == rb.camera.rate_hz);
  CHECK(ra.camera.pixel_noise_sigma == rb.camera.pixel_noise_sigma);
  requirePoseNear(ra.camera.T_I_C, rb.camera.T_I_C, pose_tol);
  requirePoseNear(ra.T_I_O, rb.T_I_O, pose_tol);
  CHECK(a.dataset.timestamp_policy == b.dataset.timestamp_policy);
}

}  // namespace

TEST_CASE("config: both shipped configs load", "[config]") {
  const SkidvioConfig sim = loadConfigFile(sourceDir() + "/config/sim_robot.yaml");
  CHECK(sim.robot.imu.rate_hz == 200.0);
  CHECK(sim.robot.wheels.rate_hz == 100.0);
  CHECK(sim.robot.camera.rate_hz == 10.0);
  CHECK(sim.robot.camera.intrinsics.width == 640);
  CHECK(sim.robot.camera.intrinsics.height == 400);
  CHECK(sim.robot.camera.intrinsics.distortion == DistortionModel::kRadtan);
  // Camera looks forward: its optical axis (z_C) is the robot's forward (x_O).
  const Mat3 R_O_C = sim.robot.T_I_O.R.transpose() * sim.robot.camera.T_I_C.R;
  CHECK((R_O_C.col(2) - Vec3::UnitX()).norm() < 1e-12);
  CHECK((R_O_C.col(1) + Vec3::UnitZ()).norm() < 1e-12);  // image down = robot down

  const SkidvioConfig jackal = loadConfigFile(sourceDir() + "/config/jackal.yaml");
  CHECK(jackal.robot.kinematics.track_width == 0.376);
  CHECK(jackal.robot.kinematics.wheel_radius == 0.098);
  CHECK(jackal.robot.kinematics.xi_prior(XiIndex::Y_l) == Approx(1.5 * 0.376 / 2).epsilon(1e-3));
  CHECK(jackal.robot.kinematics.xi_prior(XiIndex::Y_r) == Approx(-1.5 * 0.376 / 2).epsilon(1e-3));
}

TEST_CASE("config: a missing file is an InputError naming it", "[config]") {
  CHECK_THROWS_AS(loadConfigFile("/nonexistent/skidvio.yaml"), InputError);
  CHECK_THROWS_WITH(loadConfigFile("/nonexistent/skidvio.yaml"), Catch::Contains("/nonexistent/skidvio.yaml"));
}

TEST_CASE("config: defaults apply for absent keys", "[config]") {
  const SkidvioConfig c = parseConfig(replaceLine(minimalConfig(), 2, "  gravity_magnitude: 9.80"), "test.yaml");
  const ImuOptions imu_defaults;
  CHECK(c.robot.imu.rate_hz == imu_defaults.rate_hz);
  CHECK(c.robot.imu.rate_hz == 200.0);
  CHECK(c.robot.imu.gyroscope_noise_density == imu_defaults.gyroscope_noise_density);
  CHECK(c.robot.imu.accelerometer_random_walk == imu_defaults.accelerometer_random_walk);
  CHECK(c.robot.imu.gravity_magnitude == 9.80);  // the one key given
  CHECK(c.robot.wheels.rate_hz == 100.0);
  CHECK(c.robot.wheels.speed_noise_density == WheelOptions().speed_noise_density);
  CHECK(c.robot.camera.rate_hz == 10.0);
  CHECK(c.robot.camera.pixel_noise_sigma == 1.0);
  CHECK(c.robot.kinematics.xi_prior_sigma == KinematicsOptions().xi_prior_sigma);
  CHECK(c.robot.kinematics.wheel_radius == 0.0);
  CHECK(c.dataset.timestamp_policy == TimestampPolicy::kDropAndWarn);
  // Absent xi prior: the differential-drive xi of the track width.
  CHECK(c.robot.kinematics.xi_prior == differentialDriveXi(0.4));
}

TEST_CASE("config: wheel noise density converts to a per-sample sigma", "[config]") {
  WheelOptions w;
  w.rate_hz = 100.0;
  w.speed_noise_density = 5e-3;
  CHECK(w.speedSigmaPerSample() == Approx(0.05));
}

TEST_CASE("config: Kalibr's T_cam_imu becomes T_I_C (checked on known points)", "[config]") {
  // Minimal config: camera z = IMU x, camera x = -IMU y, camera y = -IMU z;
  // the IMU origin is at [0, 0.1, -0.2] in C, so the camera is at [0.2, 0, 0.1] in I.
  const SkidvioConfig c = parseConfig(minimalConfig(), "test.yaml");
  const Pose& T_I_C = c.robot.camera.T_I_C;
  CHECK((T_I_C.p - Vec3(0.2, 0.0, 0.1)).norm() < 1e-15);
  // A point 1 m in front of the camera is 1.2 m ahead of the IMU, 0.1 m up.
  CHECK((T_I_C * Vec3(0, 0, 1) - Vec3(1.2, 0.0, 0.1)).norm() < 1e-15);
  // A point to the camera's right (x_C) is to the IMU's right (-y_I).
  CHECK((T_I_C * Vec3(1, 0, 0) - Vec3(0.2, -1.0, 0.1)).norm() < 1e-15);

  // A general transform: p_C = T_cam_imu * p_I must hold for the loaded T_I_C.
  const Pose T_C_I(ExpQuat(Vec3(0.3, -1.1, 0.7)), Vec3(0.05, -0.12, 0.31));
  std::ostringstream m;
  m << "  T_cam_imu:\n";
  for (int r = 0; r < 3; ++r) {
    m << "    - [";
    for (int col = 0; col < 3; ++col) m << ConfigWriter::formatNumber(T_C_I.R(r, col)) << ", ";
    m << ConfigWriter::formatNumber(T_C_I.p(r)) << "]\n";
  }
  m << "    - [0, 0, 0, 1]";
  std::string text = minimalConfig();
  for (std::size_t line = 11; line <= 14; ++line) text = replaceLine(text, line, "");  // old rows
  text = replaceLine(text, 10, m.str());
  const SkidvioConfig g = parseConfig(text, "test.yaml");
  const Vec3 p_I(0.4, -0.3, 2.0);
  const Vec3 p_C = T_C_I.R * p_I + T_C_I.p;
  CHECK((g.robot.camera.T_I_C * p_C - p_I).norm() < 1e-12);
}

TEST_CASE("config: write -> load gives the same config", "[config]") {
  SECTION("the shipped sim robot") {
    const SkidvioConfig a = loadConfigFile(sourceDir() + "/config/sim_robot.yaml");
    const SkidvioConfig b = parseConfig(configToYaml(a), "effective.yaml");
    requireSameConfig(a, b, 0.0);
  }
  SECTION("every field changed from its default, general rotations") {
    SkidvioConfig a = loadConfigFile(sourceDir() + "/config/sim_robot.yaml");
    a.robot.imu.rate_hz = 400.5;
    a.robot.imu.gyroscope_noise_density = 1.0 / 3.0 * 1e-3;
    a.robot.imu.gyroscope_random_walk = 2.0 / 7.0 * 1e-5;
    a.robot.imu.accelerometer_noise_density = std::sqrt(2.0) * 1e-3;
    a.robot.imu.accelerometer_random_walk = M_PI * 1e-4;
    a.robot.imu.gravity_magnitude = 9.80665;
    a.robot.wheels.rate_hz = 47.0;
    a.robot.wheels.speed_noise_density = 0.0123456789;
    a.robot.kinematics.track_width = 0.5;
    a.robot.kinematics.wheel_radius = 0.11;
    a.robot.kinematics.xi_prior << 0.013, 0.31, -0.27, 0.93, 0.88;
    a.robot.kinematics.xi_prior_sigma << 0.02, 0.03, 0.04, 0.05, 0.06;
    a.robot.kinematics.xi_random_walk << 0.0, 1e-4, 2e-4, 3e-4, 4e-4;
    a.robot.camera.intrinsics.distortion = DistortionModel::kEquidistant;
    a.robot.camera.intrinsics.fx = 458.654;
    a.robot.camera.intrinsics.cy = 255.238;
    a.robot.camera.intrinsics.distortion_coeffs = {-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05};
    a.robot.camera.intrinsics.width = 752;
    a.robot.camera.intrinsics.height = 480;
    a.robot.camera.rate_hz = 20.0;
    a.robot.camera.pixel_noise_sigma = 0.7;
    a.robot.camera.T_I_C = Pose(ExpQuat(Vec3(1.2, -0.4, 2.9)), Vec3(0.1, -0.02, 0.3));
    a.robot.T_I_O = Pose(ExpQuat(Vec3(0.01, 0.02, -0.5)), Vec3(-0.05, 0.01, -0.2));
    a.dataset.timestamp_policy = TimestampPolicy::kError;
    const SkidvioConfig b = parseConfig(configToYaml(a), "effective.yaml");
    // T_I_C goes through one inversion each way.
    requireSameConfig(a, b, 1e-14);
    // Rotations survive exactly (transposes); only p_I_C = -R (-R^T p) may move by an ulp.
    CHECK(a.robot.camera.T_I_C.R == b.robot.camera.T_I_C.R);
    CHECK(a.robot.T_I_O.R == b.robot.T_I_O.R);
    CHECK(a.robot.T_I_O.p == b.robot.T_I_O.p);
  }
}

TEST_CASE("config: writeConfigFile writes a file loadConfigFile reads back", "[config]") {
  const SkidvioConfig a = loadConfigFile(sourceDir() + "/config/jackal.yaml");
  const skidvio::test::TempDir tmp;  // not a fixed name: two test runs at once must not share it
  const std::filesystem::path path = tmp.path() / "effective.yaml";
  writeConfigFile(a, path.string());
  const SkidvioConfig b = loadConfigFile(path.string());
  requireSameConfig(a, b, 0.0);
  CHECK_THROWS_AS(writeConfigFile(a, "/nonexistent/dir/x.yaml"), InputError);
}
