#include "tools/sim/drawn_robot.h"

#include <algorithm>
#include <cmath>
#include <random>

namespace skidvio::sim {

namespace {

/// Uniform in [0, 1) from the top 53 bits of one draw.
double unit(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }
double uniform(std::mt19937_64& rng, double lo, double hi) { return lo + (hi - lo) * unit(rng); }
double logUniform(std::mt19937_64& rng, double lo, double hi) {
  return std::exp(uniform(rng, std::log(lo), std::log(hi)));
}
double radians(double deg) { return deg * M_PI / 180.0; }

Mat3 rotX(double a) { return Eigen::AngleAxisd(a, Vec3::UnitX()).toRotationMatrix(); }
Mat3 rotY(double a) { return Eigen::AngleAxisd(a, Vec3::UnitY()).toRotationMatrix(); }
Mat3 rotZ(double a) { return Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix(); }

}  // namespace

DrawnRobot drawRobot(std::uint64_t seed) {
  // Its own stream: "robot" and the seed through seed_seq, never the scenario's mt19937_64(seed).
  std::seed_seq sequence{0x726f626fu, 0x74u, static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32)};
  std::mt19937_64 rng(sequence);
  DrawnRobot d;
  d.seed = seed;
  // Every value is drawn, in this order, whatever the others are, so a range
  // change moves only its own value.
  d.imu_noise_factor = logUniform(rng, 1.0, 30.0);
  constexpr double kImuRates[] = {50.0, 100.0, 200.0, 400.0};
  d.imu_rate_hz = kImuRates[std::min<int>(3, static_cast<int>(4.0 * unit(rng)))];
  d.wheel_rate_hz = std::round(logUniform(rng, 10.0, 100.0));
  const bool smoothed = unit(rng) < 0.5;
  const double window_s = unit(rng);
  d.wheel_smoothing_s = smoothed ? window_s : 0.0;
  d.focal_px = uniform(rng, 300.0, 500.0);
  d.principal_offset_px.x() = uniform(rng, -10.0, 10.0);
  d.principal_offset_px.y() = uniform(rng, -10.0, 10.0);
  d.p_O_C.x() = uniform(rng, 0.1, 0.4);
  d.p_O_C.y() = 0.0;
  d.p_O_C.z() = uniform(rng, 0.2, 0.5);
  d.camera_pitch_down_deg = uniform(rng, 0.0, 15.0);
  d.camera_yaw_deg = uniform(rng, -5.0, 5.0);
  d.camera_roll_deg = uniform(rng, -3.0, 3.0);
  d.track_width_error = uniform(rng, 0.8, 1.2);
  d.alpha_scale = uniform(rng, 0.8, 1.0);
  d.camera_clock_offset_s = uniform(rng, 0.0, 0.05);
  return d;
}

Mat3 drawnCameraRotation(const DrawnRobot& d) {
  Mat3 R_O_Cforward;  // columns: the camera's x (right), y (down), z (forward) in O
  R_O_Cforward << 0.0, 0.0, 1.0,  //
      -1.0, 0.0, 0.0,             //
      0.0, -1.0, 0.0;
  // Ry(+a) turns O's x axis towards -z: a positive pitch looks down.
  const Mat3 R_O_Cmount =
      rotZ(radians(d.camera_yaw_deg)) * rotY(radians(d.camera_pitch_down_deg)) * rotX(radians(d.camera_roll_deg));
  return R_O_Cmount * R_O_Cforward;
}

/// The true robot as computed, before it passes through a config file.
namespace {

RobotConfig drawnRobotConfig(const RobotConfig& base, const DrawnRobot& d) {
  RobotConfig r = base;
  r.imu.rate_hz = d.imu_rate_hz;
  r.imu.gyroscope_noise_density *= d.imu_noise_factor;
  r.imu.gyroscope_random_walk *= d.imu_noise_factor;
  r.imu.accelerometer_noise_density *= d.imu_noise_factor;
  r.imu.accelerometer_random_walk *= d.imu_noise_factor;
  r.wheels.rate_hz = d.wheel_rate_hz;
  CameraIntrinsics& k = r.camera.intrinsics;
  k.fx = k.fy = d.focal_px;
  k.cx = 0.5 * (k.width - 1) + d.principal_offset_px.x();
  k.cy = 0.5 * (k.height - 1) + d.principal_offset_px.y();
  r.camera.T_I_C = base.T_I_O * Pose(drawnCameraRotation(d), d.p_O_C);
  return r;
}

}  // namespace

RobotConfig simulatedRobot(const RobotConfig& base, const DrawnRobot& d) {
  // Through the text of config.yaml (T_cam_imu is inverted on the way in and out), so that simulating
  // with the written config.yaml gives the same bytes to the last digit.
  SkidvioConfig c;
  c.robot = drawnRobotConfig(base, d);
  return parseConfig(configToYaml(c), "drawn robot").robot;
}

SimulatorOptions applyDrawnRobot(SimulatorOptions options, const DrawnRobot& d) {
  options.xi.alpha_scale = d.alpha_scale;
  options.sensors.wheel_smoothing_s = d.wheel_smoothing_s;
  options.sensors.camera_clock_offset_s = d.camera_clock_offset_s;
  return options;
}

double nominalTrackWidth(const RobotConfig& base, const DrawnRobot& d) {
  return base.kinematics.track_width * d.track_width_error;
}

SkidvioConfig estimatorConfig(const SkidvioConfig& base, const DrawnRobot& d) {
  SkidvioConfig c = base;
  c.robot = drawnRobotConfig(base.robot, d);  // written as is: simulatedRobot is what reading it gives
  c.robot.kinematics.track_width = nominalTrackWidth(base.robot, d);
  // Y = (base's Y / b) * wrong b: the skid factor of base's prior applied to the wrong geometry.
  c.robot.kinematics.xi_prior(XiIndex::Y_l) *= d.track_width_error;
  c.robot.kinematics.xi_prior(XiIndex::Y_r) *= d.track_width_error;
  return c;
}

std::string drawnRobotYaml(const RobotConfig& base, const DrawnRobot& d) {
  const RobotConfig truth = simulatedRobot(base, d);
  ConfigWriter w;
  w.comment("skidvio simulate: the robot drawn for this seed (docs/simulator.md \"Drawn robots\")");
  w.write("seed", std::to_string(d.seed), "the robot's own stream of this seed");
  w.write("imu_noise_factor", d.imu_noise_factor, "-, times every IMU density of the base robot, log-uniform [1, 30]");
  w.write("imu_rate_hz", d.imu_rate_hz, "Hz, one of 50, 100, 200, 400");
  w.write("wheel_rate_hz", d.wheel_rate_hz, "Hz, log-uniform [10, 100], rounded");
  w.write("wheel_smoothing_s", d.wheel_smoothing_s, "s, moving-average window of the wheel stream, 0 = none");
  w.write("wheel_lag_s", 0.5 * d.wheel_smoothing_s, "s, the lag of that average for slow motion (half the window)");
  w.write("focal_px", d.focal_px, "px, fx = fy, uniform [300, 500]");
  w.write("principal_offset_px", d.principal_offset_px, "px, [u, v] from the image centre, each uniform [-10, 10]");
  w.write("p_O_C", d.p_O_C, "m, camera in O: forward [0.1, 0.4], 0, up [0.2, 0.5]");
  w.write("camera_pitch_down_deg", d.camera_pitch_down_deg, "deg, uniform [0, 15]");
  w.write("camera_yaw_deg", d.camera_yaw_deg, "deg, uniform [-5, 5], positive left");
  w.write("camera_roll_deg", d.camera_roll_deg, "deg, uniform [-3, 3]");
  w.write("camera_clock_offset_s", d.camera_clock_offset_s,
          "s, the camera's clock lags the IMU's, uniform [0, 0.05] (config.yaml: camera.time_offset_s 0)");
  w.writeTransform("T_I_C", truth.camera.T_I_C, "the true camera in I (config.yaml holds it as T_cam_imu)");
  w.write("track_width_error", d.track_width_error, "-, nominal / true track width, uniform [0.8, 1.2]");
  w.write("true_track_width_m", base.kinematics.track_width, "m, what the simulator's terrain xi belong to");
  w.write("nominal_track_width_m", nominalTrackWidth(base, d), "m, what config.yaml tells the estimator");
  w.write("alpha_scale", d.alpha_scale, "-, times the true alphas of every terrain, uniform [0.8, 1.0]");
  return w.str();
}

}  // namespace skidvio::sim
