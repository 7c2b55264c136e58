#include "filter/divergence_monitor.h"

#include <algorithm>
#include <sstream>

namespace skidvio {

std::string DivergenceMonitor::observe(const DivergenceInput& in) {
  if (in.odometry_rejected) ++rejection_streak_;
  if (in.odometry_used) rejection_streak_ = 0;
  std::ostringstream why;
  if (in.wheels_valid) {
    const double wheel_speed = in.v_wheels_O.head<2>().norm();
    const double difference = (in.v_filter_O.head<2>() - in.v_wheels_O.head<2>()).norm();
    const bool off = difference > std::max(options_.speed_abs_m_s, options_.speed_rel * wheel_speed);
    speed_streak_ = off ? speed_streak_ + 1 : 0;
    if (speed_streak_ >= options_.speed_keyframes) {
      why << "filter speed " << in.v_filter_O.head<2>().norm() << " m/s against the wheels' " << wheel_speed
          << " m/s for " << speed_streak_ << " keyframes";
    }
  }
  const double speed = in.v_filter_O.head<2>().norm();
  limit_streak_ = in.speed_limit_m_s > 0.0 && speed > in.speed_limit_m_s ? limit_streak_ + 1 : 0;
  if (why.str().empty() && limit_streak_ >= options_.speed_keyframes) {
    why << "filter speed " << speed << " m/s beyond the robot's top speed " << in.speed_limit_m_s << " m/s for "
        << limit_streak_ << " keyframes";
  }
  jumped_ = false;
  if (in.estimate_step_m >= 0.0 && in.wheel_distance_m >= 0.0) {
    jumped_ = in.estimate_step_m >
              in.wheel_distance_m + std::max(options_.jump_abs_m, options_.jump_rel * in.wheel_distance_m);
    jump_streak_ = jumped_ ? jump_streak_ + 1 : 0;
    if (why.str().empty() && jump_streak_ >= options_.speed_keyframes) {
      why << "the estimate jumped " << in.estimate_step_m << " m while the wheels drove " << in.wheel_distance_m
          << " m, " << jump_streak_ << " keyframes in a row";
    }
  }
  // A streak of rejections alone is reported, not repaired: a model that is
  // wrong (the ordinary model's track in every turn) is rejected as steadily
  // as a diverged state, and re-initializing its velocity through that model
  // made the demo's ordinary run worse (0.47 -> 0.76 %).
  rejection_streak_reached_ = options_.rejection_streak > 0 && rejection_streak_ >= options_.rejection_streak;
  if (rejection_streak_reached_) rejection_streak_ = 0;
  if (!why.str().empty()) reset();
  return why.str();
}

}  // namespace skidvio
