#include "filter/keyframe_policy.h"

#include <cmath>

namespace skidvio {

KeyframeReason keyframeDecision(const MotionSinceKeyframe& motion, const KeyframePolicyOptions& options) {
  if (motion.elapsed_s < options.min_interval_s) return KeyframeReason::kNone;
  if (motion.distance_m >= options.min_translation_m) return KeyframeReason::kTranslation;
  if (std::abs(motion.yaw_rad) >= options.min_rotation_deg * M_PI / 180.0) return KeyframeReason::kRotation;
  if (!motion.still && motion.elapsed_s >= options.max_interval_s) return KeyframeReason::kMaxInterval;
  return KeyframeReason::kNone;
}

}  // namespace skidvio
