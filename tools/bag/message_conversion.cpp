#include "tools/bag/message_conversion.h"

#include <cmath>
#include <stdexcept>

#include "tools/bag/bag_topics.h"
#include "tools/bag/image_conversion.h"

namespace skidvio::bag {

TimeNs messageStamp(const ros::Time& header_stamp, TimeNs fallback_ns, StampSource source, bool* zero_stamp) {
  const bool use_header = source == StampSource::kHeader && !header_stamp.isZero();
  if (zero_stamp) *zero_stamp = source == StampSource::kHeader && header_stamp.isZero();
  return use_header ? static_cast<TimeNs>(header_stamp.toNSec()) : fallback_ns;
}

std::string missingWheelOptions(const std::string& wheels_type, const std::string& topic,
                                const BagImportOptions& options) {
  if (wheels_type == msg_type::kJointState) {
    if (!(options.wheel_radius > 0.0))
      return "wheel0 from sensor_msgs/JointState (" + topic +
             ") needs the wheel radius: give --config robot.yaml (kinematics.wheel_radius), "
             "wheels.wheel_radius in the bag-import YAML, or --wheel-radius";
    if (options.left_joints.empty() != options.right_joints.empty())
      return "give the wheel joints of both sides (left_joints and right_joints), or neither";
  }
  if (wheels_type == msg_type::kOdometry && !(options.effective_track_width > 0.0))
    return "wheel0 from nav_msgs/Odometry (" + topic +
           ") needs the controller's effective track width: wheels.effective_track_width or "
           "wheels.track_width_multiplier with --config robot.yaml (or --effective-track-width, "
           "--track-width-multiplier)";
  return "";
}

std::string withoutLeadingSlash(const std::string& frame) {
  return (!frame.empty() && frame[0] == '/') ? frame.substr(1) : frame;
}

std::optional<ImuSample> ImuConverter::convert(const sensor_msgs::Imu& msg, TimeNs t_ns) {
  // sensor_msgs/Imu: covariance[0] == -1 means "this field is not provided".
  if (msg.angular_velocity_covariance[0] == -1.0 || msg.linear_acceleration_covariance[0] == -1.0) {
    ++no_data_;
    return std::nullopt;
  }
  const Vec3 w_M(msg.angular_velocity.x, msg.angular_velocity.y, msg.angular_velocity.z);
  const Vec3 a_M(msg.linear_acceleration.x, msg.linear_acceleration.y, msg.linear_acceleration.z);
  if (!w_M.allFinite() || !a_M.allFinite()) {
    ++non_finite_;
    return std::nullopt;
  }
  const std::string frame = withoutLeadingSlash(msg.header.frame_id);
  frames_.insert(frame);
  bool rotate = true;
  if (!options_.imu_frame_id.empty()) {
    rotate = frame != withoutLeadingSlash(options_.imu_frame_id);
    if (rotate && !options_.has_R_I_M)
      throw std::invalid_argument("message frame '" + frame + "' is not the IMU frame '" + options_.imu_frame_id +
                                  "' and no rotation from it is given (imu.R_I_M or --imu-rotation)");
  }
  if (rotate && options_.has_R_I_M) ++rotated_;
  ImuSample s;
  s.t_ns = t_ns;
  s.w_m = rotate ? Vec3(options_.R_I_M * w_M) : w_M;
  s.a_m = rotate ? Vec3(options_.R_I_M * a_M) : a_M;
  return s;
}

std::optional<WheelSample> WheelConverter::convert(const sensor_msgs::JointState& msg, TimeNs t_ns) {
  if (!joints_) {
    if (!options_.left_joints.empty()) joints_ = WheelJoints{options_.left_joints, options_.right_joints};
    else if (!msg.name.empty()) joints_ = detectWheelJoints(msg.name);
  }
  const std::optional<TrackSpeeds> speeds =
      joints_ ? trackSpeedsFromJoints(msg.name, msg.velocity, *joints_, options_.wheel_radius) : std::nullopt;
  if (!speeds) {
    ++unusable_;
    return std::nullopt;
  }
  return WheelSample{t_ns, speeds->v_left, speeds->v_right};
}

std::optional<WheelSample> WheelConverter::convert(const nav_msgs::Odometry& msg, TimeNs t_ns) {
  const double v = msg.twist.twist.linear.x;
  const double w = msg.twist.twist.angular.z;
  if (!std::isfinite(v) || !std::isfinite(w)) {
    ++unusable_;
    return std::nullopt;
  }
  const TrackSpeeds speeds = trackSpeedsFromTwist(v, w, options_.effective_track_width);
  return WheelSample{t_ns, speeds.v_left, speeds.v_right};
}

cv::Mat imageFromMessage(const sensor_msgs::Image& msg) {
  return imageFromRaw(msg.encoding, msg.width, msg.height, msg.step, msg.is_bigendian != 0, msg.data.data(),
                      msg.data.size());
}

cv::Mat imageFromMessage(const sensor_msgs::CompressedImage& msg) { return imageFromCompressed(msg.format, msg.data); }

}  // namespace skidvio::bag
