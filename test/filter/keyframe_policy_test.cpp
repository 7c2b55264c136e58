#include <catch2/catch.hpp>

#include "filter/keyframe_policy.h"

using namespace skidvio;

TEST_CASE("keyframes come from odometer motion, never while standing still", "[keyframe]") {
  const KeyframePolicyOptions o;  // 0.2 m, 3 deg, 1 s, 0.05 s
  auto decide = [&](double d, double yaw_deg, double t, bool still = false) {
    return keyframeDecision({d, yaw_deg * M_PI / 180.0, t, still}, o);
  };
  CHECK(decide(0.19, 2.9, 0.5) == KeyframeReason::kNone);
  CHECK(decide(0.2, 0.0, 0.5) == KeyframeReason::kTranslation);
  CHECK(decide(0.0, -3.0, 0.5) == KeyframeReason::kRotation);
  CHECK(decide(0.05, 1.0, 1.0) == KeyframeReason::kMaxInterval);
  CHECK(decide(0.0, 0.0, 30.0, true) == KeyframeReason::kNone);  // parked: ZUPT, no clones
  CHECK(decide(5.0, 90.0, 0.01) == KeyframeReason::kNone);       // too soon after the last one
}
