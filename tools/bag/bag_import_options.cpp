#include "tools/bag/bag_import_options.h"

#include <Eigen/SVD>

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/config_file.h"
#include "core/error.h"

namespace skidvio::bag {

namespace {

const EnumNames<StampSource>& stampSourceNames() {
  static const EnumNames<StampSource> names = {{"header", StampSource::kHeader}, {"bag", StampSource::kBag}};
  return names;
}

/// A YAML list of joint names becomes the comma-separated string that
/// readBagImportOptions reads (ConfigReader has no list-of-strings read).
void flattenJointList(YAML::Node wheels, const std::string& key, const std::string& file) {
  YAML::Node list = wheels[key];
  if (!list.IsSequence()) return;
  std::string joined;
  for (const YAML::Node& item : list) {
    if (!item.IsScalar() || item.Scalar().empty() || item.Scalar().find(',') != std::string::npos)
      throw InputError(file, static_cast<std::size_t>(item.Mark().line + 1),
                       "wheels." + key + ": expected a list of joint names");
    joined += (joined.empty() ? "" : ",") + item.Scalar();
  }
  wheels[key] = joined;
}

}  // namespace

std::vector<std::string> splitNames(const std::string& text) {
  std::vector<std::string> names;
  std::stringstream in(text);
  std::string part;
  while (std::getline(in, part, ',')) {
    const auto b = part.find_first_not_of(" \t");
    if (b == std::string::npos) continue;
    const auto e = part.find_last_not_of(" \t");
    names.push_back(part.substr(b, e - b + 1));
  }
  return names;
}

Mat3 checkedRotation(const Mat3& R) {
  if (!R.allFinite()) throw std::invalid_argument("rotation has a non-finite element");
  const double err = (R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff();
  if (err > kMaxRotationOrthonormalityError)
    throw std::invalid_argument("not a rotation: max |R^T R - I| = " + std::to_string(err));
  if (R.determinant() < 0) throw std::invalid_argument("not a rotation: determinant -1 (a reflection)");
  const Eigen::JacobiSVD<Mat3> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  return svd.matrixU() * svd.matrixV().transpose();
}

void readBagImportOptions(ConfigReader& in, BagImportOptions& options) {
  ConfigReader topics = in.child("topics");
  topics.read("imu", options.topics.imu);
  topics.read("wheels", options.topics.wheels);
  topics.read("camera", options.topics.camera);
  topics.read("gps", options.topics.gps);

  ConfigReader imu = in.child("imu");
  imu.read("frame_id", options.imu_frame_id);
  Mat3 R = Mat3::Identity();
  if (imu.read("R_I_M", R)) {
    try {
      options.R_I_M = checkedRotation(R);
    } catch (const std::invalid_argument& e) {
      throw imu.error("R_I_M", e.what());
    }
    options.has_R_I_M = true;
  }

  ConfigReader wheels = in.child("wheels");
  std::string names;
  if (wheels.read("left_joints", names)) options.left_joints = splitNames(names);
  if (wheels.read("right_joints", names)) options.right_joints = splitNames(names);
  wheels.readPositive("wheel_radius", options.wheel_radius);
  wheels.readPositive("effective_track_width", options.effective_track_width);
  wheels.readPositive("track_width_multiplier", options.track_width_multiplier);

  ConfigReader time = in.child("time");
  time.readEnum("stamp", options.stamp, stampSourceNames());
}

BagImportOptions loadBagImportOptions(const std::string& path) {
  YAML::Node doc = loadYamlFile(path, "bag-import");
  if (doc.IsMap() && doc["wheels"].IsMap()) {
    flattenJointList(doc["wheels"], "left_joints", path);
    flattenJointList(doc["wheels"], "right_joints", path);
  }
  ConfigReader root(doc, path);
  BagImportOptions options;
  readBagImportOptions(root, options);
  root.finish();
  return options;
}

void applyRobotConfig(const RobotConfig& robot, BagImportOptions& options) {
  if (options.wheel_radius <= 0.0 && robot.kinematics.wheel_radius > 0.0)
    options.wheel_radius = robot.kinematics.wheel_radius;
  if (options.effective_track_width <= 0.0 && options.track_width_multiplier > 0.0)
    options.effective_track_width = options.track_width_multiplier * robot.kinematics.track_width;
}

}  // namespace skidvio::bag
