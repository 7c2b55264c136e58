#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <set>
#include <string>

#include "core/config_file.h"
#include "core/dataset.h"
#include "support/temp_dir.h"
#include "tools/run/run_config.h"
#include "tools/sim/dataset_export.h"
#include "tools/sim/drawn_robot.h"
#include "tools/sim/simulator.h"

using namespace skidvio;
using namespace skidvio::sim;

namespace {

SkidvioConfig simRobotConfig() { return loadConfigFile(std::string(SKIDVIO_SOURCE_DIR) + "/config/sim_robot.yaml"); }

double degrees(double rad) { return rad * 180.0 / M_PI; }

/// Every drawn value of a robot, by name, for comparisons.
std::map<std::string, double> valuesOf(const DrawnRobot& d) {
  return {{"imu_noise_factor", d.imu_noise_factor},
          {"imu_rate_hz", d.imu_rate_hz},
          {"wheel_rate_hz", d.wheel_rate_hz},
          {"wheel_smoothing_s", d.wheel_smoothing_s},
          {"focal_px", d.focal_px},
          {"cx_offset", d.principal_offset_px.x()},
          {"cy_offset", d.principal_offset_px.y()},
          {"forward", d.p_O_C.x()},
          {"up", d.p_O_C.z()},
          {"pitch", d.camera_pitch_down_deg},
          {"yaw", d.camera_yaw_deg},
          {"roll", d.camera_roll_deg},
          {"track_width_error", d.track_width_error},
          {"alpha_scale", d.alpha_scale},
          {"camera_clock_offset_s", d.camera_clock_offset_s}};
}

}  // namespace

TEST_CASE("The same seed draws the same robot and different seeds draw different ones", "[sim][drawn_robot]") {
  CHECK(valuesOf(drawRobot(101)) == valuesOf(drawRobot(101)));
  CHECK(drawRobot(101).seed == 101);
  const std::map<std::string, double> a = valuesOf(drawRobot(101)), b = valuesOf(drawRobot(102));
  int differing = 0;
  for (const auto& [name, value] : a) differing += value != b.at(name) ? 1 : 0;
  CHECK(differing >= 10);  // the continuous values all differ; a rate or the smoothing switch may coincide
  // Seeds that differ only in their upper 32 bits draw different robots too.
  CHECK(valuesOf(drawRobot(5)) != valuesOf(drawRobot(5 + (std::uint64_t{1} << 32))));
}

TEST_CASE("Every drawn robot value lies in its range", "[sim][drawn_robot]") {
  std::set<double> imu_rates;
  int smoothed = 0;
  double min_factor = 1e9, max_factor = 0.0, min_wheel = 1e9, max_wheel = 0.0;
  const int n = 2000;
  for (int seed = 1; seed <= n; ++seed) {
    const DrawnRobot d = drawRobot(static_cast<std::uint64_t>(seed));
    CAPTURE(seed);
    CHECK(d.imu_noise_factor >= 1.0);
    CHECK(d.imu_noise_factor <= 30.0);
    min_factor = std::min(min_factor, d.imu_noise_factor);
    max_factor = std::max(max_factor, d.imu_noise_factor);
    CHECK((d.imu_rate_hz == 50.0 || d.imu_rate_hz == 100.0 || d.imu_rate_hz == 200.0 || d.imu_rate_hz == 400.0));
    imu_rates.insert(d.imu_rate_hz);
    CHECK(d.wheel_rate_hz >= 10.0);
    CHECK(d.wheel_rate_hz <= 100.0);
    CHECK(d.wheel_rate_hz == std::round(d.wheel_rate_hz));
    min_wheel = std::min(min_wheel, d.wheel_rate_hz);
    max_wheel = std::max(max_wheel, d.wheel_rate_hz);
    CHECK(d.wheel_smoothing_s >= 0.0);
    CHECK(d.wheel_smoothing_s <= 1.0);
    smoothed += d.wheel_smoothing_s > 0.0 ? 1 : 0;
    CHECK(d.focal_px >= 300.0);
    CHECK(d.focal_px <= 500.0);
    CHECK(d.principal_offset_px.cwiseAbs().maxCoeff() <= 10.0);
    CHECK(d.p_O_C.x() >= 0.1);
    CHECK(d.p_O_C.x() <= 0.4);
    CHECK(d.p_O_C.y() == 0.0);
    CHECK(d.p_O_C.z() >= 0.2);
    CHECK(d.p_O_C.z() <= 0.5);
    CHECK(d.camera_pitch_down_deg >= 0.0);
    CHECK(d.camera_pitch_down_deg <= 15.0);
    CHECK(std::abs(d.camera_yaw_deg) <= 5.0);
    CHECK(std::abs(d.camera_roll_deg) <= 3.0);
    CHECK(d.track_width_error >= 0.8);
    CHECK(d.track_width_error <= 1.2);
    CHECK(d.alpha_scale >= 0.8);
    CHECK(d.alpha_scale <= 1.0);
    CHECK(d.camera_clock_offset_s >= 0.0);
    CHECK(d.camera_clock_offset_s <= 0.05);
    // The mounting: a rotation whose optical axis looks forward, down by the pitch, left by the yaw.
    const Mat3 R_O_C = drawnCameraRotation(d);
    CHECK((R_O_C.transpose() * R_O_C - Mat3::Identity()).norm() < 1e-12);
    CHECK(R_O_C.determinant() == Approx(1.0));
    const Vec3 axis_O = R_O_C.col(2);
    CHECK(degrees(std::asin(-axis_O.z())) == Approx(d.camera_pitch_down_deg).margin(1e-9));
    CHECK(degrees(std::atan2(axis_O.y(), axis_O.x())) == Approx(d.camera_yaw_deg).margin(1e-9));
  }
  // The ranges are used, not just respected: log-uniform factor and rate near both ends, every IMU rate,
  // smoothing on for about half the robots.
  CHECK(min_factor < 1.1);
  CHECK(max_factor > 27.0);
  CHECK(min_wheel <= 11.0);
  CHECK(max_wheel >= 95.0);
  CHECK(imu_rates.size() == 4);
  CHECK(smoothed == Approx(n / 2).margin(n / 20));
  // Log-uniform: the median factor is near sqrt(30).
  int below = 0;
  for (int seed = 1; seed <= n; ++seed) below += drawRobot(seed).imu_noise_factor < std::sqrt(30.0) ? 1 : 0;
  CHECK(below == Approx(n / 2).margin(n / 20));
}

TEST_CASE("The drawn camera rotation is not axis-aligned", "[sim][drawn_robot]") {
  DrawnRobot d;
  d.camera_pitch_down_deg = 10.0;
  d.camera_yaw_deg = 3.0;
  d.camera_roll_deg = -2.0;
  const RobotConfig robot = simulatedRobot(simRobotConfig().robot, d);
  const Mat3 R_I_C = robot.camera.T_I_C.R;
  // Every entry is far from 0 and from +-1 once all three angles are non-zero... at least most of them.
  int off_axis = 0;
  for (int i = 0; i < 9; ++i) off_axis += std::abs(R_I_C(i)) > 1e-3 && std::abs(std::abs(R_I_C(i)) - 1.0) > 1e-3;
  CHECK(off_axis >= 6);
  // With no angles the mounting is the shipped forward camera.
  const RobotConfig straight = simulatedRobot(simRobotConfig().robot, DrawnRobot{});
  CHECK((straight.camera.T_I_C.R - simRobotConfig().robot.camera.T_I_C.R).norm() < 1e-12);
  CHECK((straight.camera.T_I_C.p - simRobotConfig().robot.camera.T_I_C.p).norm() < 1e-12);
}

TEST_CASE("The written config of a drawn robot loads and states the drawn rates, noise, camera and the wrong track width",
          "[sim][drawn_robot]") {
  const SkidvioConfig base = simRobotConfig();
  const DrawnRobot d = drawRobot(7);
  const test::TempDir dir;
  writeSimulationConfig(estimatorConfig(base, d), applyDrawnRobot(builtinScenario("short"), d), 7, dir.path());
  writeDrawnRobot(base.robot, d, dir.path());
  const RunConfig run = loadRunConfig((dir.path() / "config.yaml").string());
  const RobotConfig& r = run.base.robot;
  CHECK(r.imu.rate_hz == d.imu_rate_hz);
  CHECK(r.wheels.rate_hz == d.wheel_rate_hz);
  // The IMU grade is told honestly.
  CHECK(r.imu.gyroscope_noise_density == Approx(base.robot.imu.gyroscope_noise_density * d.imu_noise_factor));
  CHECK(r.imu.accelerometer_noise_density == Approx(base.robot.imu.accelerometer_noise_density * d.imu_noise_factor));
  CHECK(r.imu.gyroscope_random_walk == Approx(base.robot.imu.gyroscope_random_walk * d.imu_noise_factor));
  CHECK(r.imu.accelerometer_random_walk == Approx(base.robot.imu.accelerometer_random_walk * d.imu_noise_factor));
  CHECK(r.camera.intrinsics.fx == d.focal_px);
  CHECK(r.camera.intrinsics.fy == d.focal_px);
  CHECK(r.camera.intrinsics.cx == Approx(319.5 + d.principal_offset_px.x()));
  CHECK(r.camera.intrinsics.cy == Approx(199.5 + d.principal_offset_px.y()));
  const Pose T_I_C_true = simulatedRobot(base.robot, d).camera.T_I_C;
  CHECK((r.camera.T_I_C.R - T_I_C_true.R).norm() < 1e-12);
  CHECK((r.camera.T_I_C.p - T_I_C_true.p).norm() < 1e-12);
  // The wrong nominal track width, and the prior made from it with the shipped Y / b skid factor (0.282 / 0.376).
  const double b = base.robot.kinematics.track_width * d.track_width_error;
  CHECK(std::abs(d.track_width_error - 1.0) > 1e-3);
  CHECK(r.kinematics.track_width == Approx(b));
  CHECK(run.filter.kinematics.track_width_m == Approx(b));
  CHECK(run.filter.kinematics.xi_prior(XiIndex::Y_l) == Approx(0.75 * b));
  CHECK(run.filter.kinematics.xi_prior(XiIndex::Y_r) == Approx(-0.75 * b));
  CHECK(run.filter.kinematics.xi_prior(XiIndex::X_v) == 0.0);
  CHECK(run.filter.kinematics.xi_prior(XiIndex::alpha_l) == 1.0);
  // The simulator options carry the truth the estimator is not told.
  const std::string sim_yaml = dir.read("simulator.yaml");
  CHECK_THAT(sim_yaml, Catch::Contains("alpha_scale: " + ConfigWriter::formatNumber(d.alpha_scale)));
  CHECK_THAT(sim_yaml, Catch::Contains("wheel_smoothing_s: " + ConfigWriter::formatNumber(d.wheel_smoothing_s)));
  // truth/robot.yaml records what was drawn.
  const std::string robot_yaml = dir.read("truth/robot.yaml");
  for (const char* key : {"imu_noise_factor", "imu_rate_hz", "wheel_rate_hz", "wheel_smoothing_s", "focal_px",
                          "camera_pitch_down_deg", "track_width_error", "true_track_width_m", "nominal_track_width_m",
                          "alpha_scale", "T_I_C"})
    CHECK_THAT(robot_yaml, Catch::Contains(std::string(key) + ":"));
  CHECK_THAT(robot_yaml, Catch::Contains("track_width_error: " + ConfigWriter::formatNumber(d.track_width_error)));
}

TEST_CASE("A drawn robot drives the scenario's path, at its own rates, with its smoothed wheels", "[sim][drawn_robot]") {
  const RobotConfig base = simRobotConfig().robot;
  SimulatorOptions o = builtinScenario("short");
  o.max_duration_s = 20.0;
  o.slip.enabled = false;   // slip grows with the track speeds, which a smaller alpha raises
  o.sensors.noise = false;
  DrawnRobot d = drawRobot(3);
  d.imu_rate_hz = 100.0;
  d.wheel_rate_hz = 50.0;
  d.wheel_smoothing_s = 0.3;
  d.alpha_scale = 0.9;
  const SimulatedData fixed = simulate(base, o, 3);
  const SimulatedData drawn = simulate(simulatedRobot(base, d), applyDrawnRobot(o, d), 3);
  CHECK(drawn.imu.size() == Approx(fixed.imu.size() / 2.0).margin(1));
  CHECK(drawn.wheels.size() == Approx(fixed.wheels.size() / 2.0).margin(1));
  // The same terrain, path and controller: the same motion (the controller knows alpha_scale), compared at the
  // common ground-truth stamps; the track speeds are 1 / 0.9 of the fixed robot's.
  std::map<TimeNs, Pose> by_time;
  for (const StampedPose& p : fixed.groundtruth) by_time[p.t_ns] = p.T;
  int compared = 0;
  double worst = 0.0;
  for (const StampedPose& p : drawn.groundtruth) {
    const auto it = by_time.find(p.t_ns);
    if (it == by_time.end()) continue;
    ++compared;
    worst = std::max(worst, (it->second.p - p.T.p).norm());
  }
  CHECK(compared == static_cast<int>(drawn.groundtruth.size()));
  // The robot's own stream changed none of the scenario's: the same terrain.
  for (double x : {-20.0, 3.0, 17.0})
    for (double y : {-9.0, 0.5, 30.0}) CHECK(drawn.terrain->height(x, y) == fixed.terrain->height(x, y));
  CHECK(worst < 1e-3);
  double speed_ratio_error = 0.0;
  for (std::size_t k = 0; k < drawn.wheels_true.size(); ++k) {
    const WheelSample& w = drawn.wheels_true[k];
    const WheelSample& f = fixed.wheels_true[2 * k];
    REQUIRE(f.t_ns == w.t_ns);
    speed_ratio_error = std::max(speed_ratio_error, std::abs(w.v_left * 0.9 - f.v_left));
  }
  CHECK(speed_ratio_error < 1e-3);
  // The true xi of the drawn robot has the scaled alphas.
  CHECK(drawn.xi_truth.front().xi(XiIndex::alpha_l) == Approx(0.9 * fixed.xi_truth.front().xi(XiIndex::alpha_l)));
  // The written wheels are the moving average of the true speeds over the last 0.3 s (trapezoid over the 50 Hz
  // truth is within 1e-3 m/s of the simulator's 1 ms average for this smooth motion).
  const int n = 15;  // 0.3 s at 50 Hz
  double worst_average = 0.0, worst_raw = 0.0;
  for (std::size_t k = n; k < drawn.wheels.size(); ++k) {
    double sum = 0.0;
    for (int j = 0; j <= n; ++j) sum += (j == 0 || j == n ? 0.5 : 1.0) * drawn.wheels_true[k - j].v_left;
    worst_average = std::max(worst_average, std::abs(drawn.wheels[k].v_left - sum / n));
    worst_raw = std::max(worst_raw, std::abs(drawn.wheels[k].v_left - drawn.wheels_true[k].v_left));
  }
  CHECK(worst_average < 1e-3);
  CHECK(worst_raw > 0.05);  // and they are not the true speeds
}

TEST_CASE("A drawn robot's dataset replays byte for byte from its config.yaml and simulator.yaml", "[sim][drawn_robot]") {
  const SkidvioConfig base = simRobotConfig();
  const DrawnRobot d = drawRobot(104);
  SimulatorOptions o = applyDrawnRobot(builtinScenario("short"), d);
  o.max_duration_s = 6.0;
  const test::TempDir dir;
  const auto first = dir.path() / "first", replay = dir.path() / "replay";
  writeSimulatedDataset(simulate(simulatedRobot(base.robot, d), o, 104), first);
  writeSimulationConfig(estimatorConfig(base, d), o, 104, first);
  // What `simulate --config first/config.yaml --scenario-file first/simulator.yaml` does.
  const RobotConfig robot = loadConfigFile((first / "config.yaml").string()).robot;
  YAML::Node doc = loadYamlFile((first / "simulator.yaml").string(), "scenario");
  ConfigReader root(doc, "simulator.yaml");
  const SimulatorOptions back = readSimulatorOptions(root, "short");
  CHECK(back.xi.alpha_scale == d.alpha_scale);
  CHECK(back.sensors.wheel_smoothing_s == d.wheel_smoothing_s);
  writeSimulatedDataset(simulate(robot, back, 104), replay);
  for (const char* f : {"imu0/data.csv", "wheel0/data.csv", "cam0/tracks.csv", "groundtruth/data.csv",
                        "gps0/data.csv", "truth/xi.csv"}) {
    CAPTURE(f);
    CHECK(dir.read(std::string("first/") + f) == dir.read(std::string("replay/") + f));
  }
}
