#include "core/robot_config.h"

#include <sstream>

#include "core/camera_model.h"

namespace skidvio {

namespace {

/// The only projection model (Kalibr's camera_model); distortion is separate.
enum class CameraProjection { kPinhole };

const EnumNames<CameraProjection>& cameraProjectionNames() {
  static const EnumNames<CameraProjection> names = {{"pinhole", CameraProjection::kPinhole}};
  return names;
}

}  // namespace

const EnumNames<DistortionModel>& distortionModelNames() {
  static const EnumNames<DistortionModel> names = {{"radtan", DistortionModel::kRadtan},
                                                   {"equidistant", DistortionModel::kEquidistant},
                                                   {"equi", DistortionModel::kEquidistant}};
  return names;
}

// --- imu --------------------------------------------------------------------

void readImuOptions(ConfigReader& in, ImuOptions& imu) {
  in.readPositive("rate_hz", imu.rate_hz);
  in.readPositive("gyroscope_noise_density", imu.gyroscope_noise_density);
  in.readPositive("gyroscope_random_walk", imu.gyroscope_random_walk);
  in.readPositive("accelerometer_noise_density", imu.accelerometer_noise_density);
  in.readPositive("accelerometer_random_walk", imu.accelerometer_random_walk);
  in.readInRange("gravity_magnitude", imu.gravity_magnitude, 9.7, 9.9);
}

void writeImuOptions(ConfigWriter& out, const ImuOptions& imu) {
  out.write("rate_hz", imu.rate_hz, "Hz");
  out.write("gyroscope_noise_density", imu.gyroscope_noise_density, "rad/s/sqrt(Hz)");
  out.write("gyroscope_random_walk", imu.gyroscope_random_walk, "rad/s^2/sqrt(Hz)");
  out.write("accelerometer_noise_density", imu.accelerometer_noise_density, "m/s^2/sqrt(Hz)");
  out.write("accelerometer_random_walk", imu.accelerometer_random_walk, "m/s^3/sqrt(Hz)");
  out.write("gravity_magnitude", imu.gravity_magnitude, "m/s^2");
}

// --- wheels -----------------------------------------------------------------

void readWheelOptions(ConfigReader& in, WheelOptions& wheels) {
  in.readPositive("rate_hz", wheels.rate_hz);
  in.readPositive("speed_noise_density", wheels.speed_noise_density);
  in.readInRange("time_offset_s", wheels.time_offset_s, -2.0, 2.0);
  in.read("time_offset_from_data", wheels.time_offset_from_data);
}

void writeWheelOptions(ConfigWriter& out, const WheelOptions& wheels) {
  out.write("rate_hz", wheels.rate_hz, "Hz");
  out.write("speed_noise_density", wheels.speed_noise_density,
            "m/s/sqrt(Hz); per sample: this * sqrt(rate_hz) m/s");
  out.write("time_offset_s", wheels.time_offset_s, "s, added to wheel stamps to put them on the IMU clock");
  out.write("time_offset_from_data", wheels.time_offset_from_data,
            "dataset runs: measure the offset from the yaw rates first and use it when reliable");
}

// --- kinematics ---------------------------------------------------------------

void readKinematicsOptions(ConfigReader& in, KinematicsOptions& kinematics) {
  in.requirePositive("track_width", kinematics.track_width);
  in.readNonNegative("wheel_radius", kinematics.wheel_radius);
  if (!in.read("xi_prior", kinematics.xi_prior)) kinematics.xi_prior = differentialDriveXi(kinematics.track_width);
  const std::string problem = xiProblem(kinematics.xi_prior);
  if (!problem.empty()) {
    throw in.error(in.has("xi_prior") ? "xi_prior" : "track_width",
                   problem + " (xi = [X_v, Y_l, Y_r, alpha_l, alpha_r])");
  }
  in.readPositive("xi_prior_sigma", kinematics.xi_prior_sigma);
  in.readNonNegative("xi_random_walk", kinematics.xi_random_walk);
}

void writeKinematicsOptions(ConfigWriter& out, const KinematicsOptions& kinematics) {
  out.write("track_width", kinematics.track_width, "m");
  out.write("wheel_radius", kinematics.wheel_radius, "m (informational)");
  out.write("xi_prior", kinematics.xi_prior, "[X_v m, Y_l m, Y_r m, alpha_l, alpha_r]");
  out.write("xi_prior_sigma", kinematics.xi_prior_sigma, "[m, m, m, -, -]");
  out.write("xi_random_walk", kinematics.xi_random_walk, "[m/sqrt(s) x3, 1/sqrt(s) x2]");
}

// --- camera -------------------------------------------------------------------

void readCameraOptions(ConfigReader& in, CameraOptions& camera) {
  CameraIntrinsics& intr = camera.intrinsics;
  CameraProjection projection = CameraProjection::kPinhole;
  in.readEnum("camera_model", projection, cameraProjectionNames());
  in.requireEnum("distortion_model", intr.distortion, distortionModelNames());

  Eigen::Vector4d k;
  in.require("intrinsics", k);
  if (k(0) <= 0.0 || k(1) <= 0.0) throw in.error("intrinsics", "focal lengths fu, fv must be positive");
  intr.fx = k(0);
  intr.fy = k(1);
  intr.cx = k(2);
  intr.cy = k(3);

  std::vector<double> coeffs;
  in.require("distortion_coeffs", coeffs);
  if (coeffs.size() != 4) {
    throw in.error("distortion_coeffs", "expected 4 values (" +
                                            std::string(intr.distortion == DistortionModel::kRadtan
                                                            ? "radtan: k1, k2, p1, p2"
                                                            : "equidistant: k1, k2, k3, k4") +
                                            "), got " + std::to_string(coeffs.size()));
  }
  intr.distortion_coeffs = coeffs;

  Vec2 resolution;
  in.require("resolution", resolution);
  for (int i = 0; i < 2; ++i) {
    if (resolution(i) < 1.0 || resolution(i) != std::floor(resolution(i)) || resolution(i) > 1e5)
      throw in.error("resolution", "expected [width, height] as positive whole numbers of pixels");
  }
  intr.width = static_cast<int>(resolution(0));
  intr.height = static_cast<int>(resolution(1));

  const std::string problem = cameraIntrinsicsProblem(intr);
  if (!problem.empty()) throw in.error("intrinsics", problem);

  Pose T_C_I;  // Kalibr T_cam_imu: maps IMU points into the camera
  in.requireRigidTransform("T_cam_imu", T_C_I);
  camera.T_I_C = T_C_I.inverse();

  in.readPositive("rate_hz", camera.rate_hz);
  in.readPositive("pixel_noise_sigma", camera.pixel_noise_sigma);
  in.readInRange("time_offset_s", camera.time_offset_s, -1.0, 1.0);
}

void writeCameraOptions(ConfigWriter& out, const CameraOptions& camera) {
  const CameraIntrinsics& intr = camera.intrinsics;
  out.writeEnum("camera_model", CameraProjection::kPinhole, cameraProjectionNames());
  out.writeEnum("distortion_model", intr.distortion, distortionModelNames(), "radtan | equidistant");
  out.write("intrinsics", (Eigen::Vector4d() << intr.fx, intr.fy, intr.cx, intr.cy).finished(),
            "[fu, fv, pu, pv] px");
  out.write("distortion_coeffs", intr.distortion_coeffs,
            intr.distortion == DistortionModel::kRadtan ? "[k1, k2, p1, p2]" : "[k1, k2, k3, k4]");
  out.write("resolution", Vec2(intr.width, intr.height), "[width, height] px");
  out.writeTransform("T_cam_imu", camera.T_I_C.inverse(), "Kalibr: maps IMU-frame points into the camera frame, m");
  out.write("rate_hz", camera.rate_hz, "Hz");
  out.write("pixel_noise_sigma", camera.pixel_noise_sigma, "px");
  out.write("time_offset_s", camera.time_offset_s, "s, added to frame stamps to put them on the IMU clock (Kalibr timeshift_cam_imu)");
}

// --- robot --------------------------------------------------------------------

void readRobotConfig(ConfigReader& root, RobotConfig& robot) {
  ConfigReader imu = root.child("imu");
  readImuOptions(imu, robot.imu);
  ConfigReader wheels = root.child("wheels");
  readWheelOptions(wheels, robot.wheels);
  ConfigReader kinematics = root.child("kinematics");
  readKinematicsOptions(kinematics, robot.kinematics);
  ConfigReader camera = root.child("camera");
  readCameraOptions(camera, robot.camera);
  root.requireRigidTransform("T_I_O", robot.T_I_O);
}

void writeRobotConfig(ConfigWriter& root, const RobotConfig& robot) {
  root.beginSection("imu");
  writeImuOptions(root, robot.imu);
  root.endSection();
  root.beginSection("wheels");
  writeWheelOptions(root, robot.wheels);
  root.endSection();
  root.beginSection("kinematics");
  writeKinematicsOptions(root, robot.kinematics);
  root.endSection();
  root.beginSection("camera");
  writeCameraOptions(root, robot.camera);
  root.endSection();
  root.writeTransform("T_I_O", robot.T_I_O, "odometer (robot base) frame in the IMU frame, m");
}

}  // namespace skidvio
