#include "tools/bag/wheel_speeds.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>

namespace skidvio::bag {

namespace {

bool contains(const std::string& name, const std::string& word) {
  std::string lower = name;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return lower.find(word) != std::string::npos;
}

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

/// Mean velocity of the joints of `side` present in the message.
std::optional<double> meanVelocity(const std::vector<std::string>& names, const std::vector<double>& velocities,
                                   const std::vector<std::string>& side) {
  double sum = 0.0;
  int count = 0;
  for (const std::string& joint : side) {
    const auto it = std::find(names.begin(), names.end(), joint);
    if (it == names.end()) continue;
    const auto index = static_cast<std::size_t>(it - names.begin());
    if (index >= velocities.size() || !std::isfinite(velocities[index])) return std::nullopt;
    sum += velocities[index];
    ++count;
  }
  if (count == 0) return std::nullopt;
  return sum / count;
}

}  // namespace

WheelJoints detectWheelJoints(const std::vector<std::string>& names) {
  const bool any_wheel = std::any_of(names.begin(), names.end(), [](const std::string& n) { return contains(n, "wheel"); });
  WheelJoints joints;
  for (const std::string& n : names) {
    if (any_wheel && !contains(n, "wheel")) continue;
    const bool left = contains(n, "left");
    const bool right = contains(n, "right");
    if (left && !right) joints.left.push_back(n);
    if (right && !left) joints.right.push_back(n);
  }
  if (joints.left.empty() || joints.right.empty())
    throw std::invalid_argument("cannot tell the left from the right wheel joints among [" + joined(names) +
                                "]; name them (wheels.left_joints/right_joints or --left-joints/--right-joints)");
  return joints;
}

std::optional<TrackSpeeds> trackSpeedsFromJoints(const std::vector<std::string>& names,
                                                 const std::vector<double>& velocities, const WheelJoints& joints,
                                                 double wheel_radius) {
  if (velocities.empty()) return std::nullopt;
  const std::optional<double> left = meanVelocity(names, velocities, joints.left);
  const std::optional<double> right = meanVelocity(names, velocities, joints.right);
  if (!left || !right) return std::nullopt;
  return TrackSpeeds{*left * wheel_radius, *right * wheel_radius};
}

TrackSpeeds trackSpeedsFromTwist(double v_x, double w_z, double effective_track_width) {
  const double half = 0.5 * effective_track_width;
  return TrackSpeeds{v_x - w_z * half, v_x + w_z * half};
}

}  // namespace skidvio::bag
