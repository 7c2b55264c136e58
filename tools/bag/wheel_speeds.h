#pragma once
/// Left and right track speeds (m/s, DESIGN.md section 2) from what ROS
/// robots publish: wheel joint rates (sensor_msgs/JointState) or the
/// controller's body twist (nav_msgs/Odometry). Nothing here uses ROS.
#include <optional>
#include <string>
#include <vector>

namespace skidvio::bag {

/// Which joints of a JointState message drive each side.
struct WheelJoints {
  std::vector<std::string> left;
  std::vector<std::string> right;
};

/// The wheel joints among `names`: every name containing "left" / "right"
/// (case-insensitive) and "wheel"; when no name contains "wheel", every name
/// containing "left" / "right". std::invalid_argument when a side has none.
WheelJoints detectWheelJoints(const std::vector<std::string>& names);

/// Track speeds of one JointState message: each side is the mean of the
/// velocities (rad/s, positive = rolling forward) of its joints present in
/// the message, times wheel_radius (m). Joints of `joints` missing from the
/// message are left out of the mean; a side with none present, a message
/// without velocities, or a non-finite velocity gives nullopt.
struct TrackSpeeds {
  double v_left = 0.0;   ///< m/s
  double v_right = 0.0;  ///< m/s
};
std::optional<TrackSpeeds> trackSpeedsFromJoints(const std::vector<std::string>& names,
                                                 const std::vector<double>& velocities, const WheelJoints& joints,
                                                 double wheel_radius);

/// Track speeds from the body twist of a differential-drive controller,
/// inverting v = (l + r)/2, w = (r - l)/b_eff:
///   l = v - w b_eff / 2,   r = v + w b_eff / 2
/// v_x in m/s along O's x, w_z in rad/s about O's z, b_eff in m (the
/// controller's wheel_separation times wheel_separation_multiplier).
TrackSpeeds trackSpeedsFromTwist(double v_x, double w_z, double effective_track_width);

}  // namespace skidvio::bag
