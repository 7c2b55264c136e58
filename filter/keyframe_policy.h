#pragma once
/// When to make a new clone (paper Sec. vi-constraint, DESIGN.md section 5):
/// when the odometer-predicted motion since the last keyframe exceeds a
/// translation or rotation threshold, or a maximum time has passed while
/// moving. Frames in between are not processed at all, and a robot standing
/// still makes no keyframes (it gets zero-velocity updates instead).
#include "core/types.h"

namespace skidvio {

struct KeyframePolicyOptions {
  double min_translation_m = 0.2;  ///< odometer path length since the last keyframe
  double min_rotation_deg = 3.0;   ///< |yaw change| since the last keyframe
  double max_interval_s = 1.0;     ///< a keyframe at least this often while moving
  double min_interval_s = 0.05;    ///< never two keyframes closer than this
};

/// Odometer motion since the last keyframe.
struct MotionSinceKeyframe {
  double distance_m = 0.0;
  double yaw_rad = 0.0;
  double elapsed_s = 0.0;
  bool still = false;  ///< the robot is standing still (see still_detector.h)
};

enum class KeyframeReason { kNone, kTranslation, kRotation, kMaxInterval };

/// The reason the frame is a keyframe, or kNone when it is skipped.
KeyframeReason keyframeDecision(const MotionSinceKeyframe& motion, const KeyframePolicyOptions& options);

}  // namespace skidvio
