#pragma once
/// Divergence detection from what the filter can see (issue 17, docs/health.md):
/// the filter's speed against the wheels' and its estimate jumping further
/// between keyframes than the wheels moved, or without wheels its speed
/// beyond the robot's top speed; a streak of rejected wheel
/// intervals is reported beside them. Either means the IMU-propagated velocity (or a bias or the
/// attitude behind it) has left what the wheels allow, and the chi-square
/// gate then keeps rejecting the one measurement that could bring it back:
/// the estimator repairs the state instead (Estimator::recoverFromDivergence).
#include <string>

#include "core/types.h"

namespace skidvio {

struct DivergenceOptions {
  /// Repair the state on a detection; off, detections are still reported.
  bool enabled = true;
  /// The filter's body velocity differs from the wheels' by more than
  /// max(speed_abs_m_s, speed_rel * |wheel speed|) ...
  double speed_abs_m_s = 0.5;
  double speed_rel = 0.5;
  /// The estimate moved further between two keyframes than the wheels did
  /// by more than max(jump_abs_m, jump_rel * wheel distance) (a correction
  /// of the past, not motion) ...
  double jump_abs_m = 0.5;
  double jump_rel = 1.0;
  /// ... either at this many consecutive keyframes (one is a slip or a jolt);
  /// and the same for a filter speed beyond DivergenceInput::speed_limit_m_s,
  /// the one sign left without wheels.
  int speed_keyframes = 3;
  /// This many wheel intervals rejected in a row (slips last a few; the xi
  /// release acts after release_xi_after_rejections) is reported, and
  /// repaired only with one of the signs above.
  int rejection_streak = 15;
};

/// What one keyframe shows; the estimator fills it.
struct DivergenceInput {
  Vec3 v_filter_O = Vec3::Zero();  ///< the filter's velocity of O, in O (m/s)
  Vec3 v_wheels_O = Vec3::Zero();  ///< the wheels' velocity of O through xi, in O (m/s)
  bool wheels_valid = false;       ///< v_wheels_O is from recent samples
  /// The robot's top speed (m/s): a filter speed beyond it is impossible,
  /// with or without wheels; 0 = no limit.
  double speed_limit_m_s = 0.0;
  bool odometry_rejected = false;  ///< this keyframe's interval was gated out
  bool odometry_used = false;      ///< applied (false: rejected, skipped or none)
  /// Planar distance between this keyframe's estimate and the previous one's (m),
  /// and what the wheels drove over the interval (m); negative: unknown.
  double estimate_step_m = -1.0;
  double wheel_distance_m = -1.0;
};

class DivergenceMonitor {
 public:
  explicit DivergenceMonitor(const DivergenceOptions& options) : options_(options) {}
  /// Empty while healthy; otherwise why the state has diverged. The streaks
  /// restart after a detection.
  std::string observe(const DivergenceInput& in);
  void reset() { speed_streak_ = limit_streak_ = rejection_streak_ = jump_streak_ = 0; }
  /// Whether the last observe() saw a jump (reported even when no recovery follows).
  bool jumped() const { return jumped_; }
  /// Whether the last observe() completed a streak of rejection_streak rejections.
  bool rejectionStreakReached() const { return rejection_streak_reached_; }

 private:
  DivergenceOptions options_;
  int speed_streak_ = 0;
  int limit_streak_ = 0;
  int rejection_streak_ = 0;
  int jump_streak_ = 0;
  bool jumped_ = false;
  bool rejection_streak_reached_ = false;
};

}  // namespace skidvio
