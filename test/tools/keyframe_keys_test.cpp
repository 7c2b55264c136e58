// The `filter.keyframe:` keys from the YAML to the keyframes the estimator
// makes over the first 20 s of `short` (support/key_effect_run.h;
// docs/config_audit.md).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "support/key_effect_run.h"

using namespace skidvio;
using test::KeyEffectRun;
using test::runWithKeys;

namespace {

long withReason(const KeyEffectRun& r, KeyframeReason reason) {
  return std::count_if(r.estimates.begin(), r.estimates.end(),
                       [&](const KeyframeEstimate& e) { return e.reason == reason; });
}

double shortestSpacingS(const KeyEffectRun& r) {
  double shortest = 1e9;
  for (std::size_t k = 1; k < r.estimates.size(); ++k)
    shortest = std::min(shortest, toSeconds(r.estimates[k].t_ns - r.estimates[k - 1].t_ns));
  return shortest;
}

// The simulated robot stands still at t (its true track speeds are zero).
bool parkedAt(TimeNs t_ns) {
  const std::vector<WheelSample>& truth = test::shortStart().wheels_true;
  const auto it = std::lower_bound(truth.begin(), truth.end(), t_ns,
                                   [](const WheelSample& w, TimeNs t) { return w.t_ns < t; });
  return it != truth.end() && std::abs(it->v_left) + std::abs(it->v_right) < 1e-9;
}

}  // namespace

TEST_CASE("filter.keyframe.min_translation_m and min_rotation_deg: the odometer motion that makes a keyframe",
          "[config][keys][keyframe]") {
  const KeyEffectRun base = runWithKeys({});
  REQUIRE(withReason(base, KeyframeReason::kTranslation) >= 15);
  REQUIRE(withReason(base, KeyframeReason::kRotation) >= 60);
  const KeyEffectRun far = runWithKeys({"filter.keyframe.min_translation_m=0.4"});
  CHECK(withReason(far, KeyframeReason::kTranslation) < 0.6 * withReason(base, KeyframeReason::kTranslation));
  const KeyEffectRun turned = runWithKeys({"filter.keyframe.min_rotation_deg=6"});
  CHECK(withReason(turned, KeyframeReason::kRotation) < 0.4 * withReason(base, KeyframeReason::kRotation));
}

TEST_CASE("filter.keyframe.max_interval_s: a keyframe at least this often while moving", "[config][keys][keyframe]") {
  const std::vector<std::string> no_motion_trigger = {"filter.keyframe.min_translation_m=100",
                                                      "filter.keyframe.min_rotation_deg=1000"};
  const KeyEffectRun every_second = runWithKeys(no_motion_trigger);
  std::vector<std::string> twice = no_motion_trigger;
  twice.push_back("filter.keyframe.max_interval_s=0.5");
  const KeyEffectRun every_half = runWithKeys(twice);
  CHECK(withReason(every_second, KeyframeReason::kTranslation) + withReason(every_second, KeyframeReason::kRotation) == 0);
  CHECK(every_second.counters.keyframes >= 12);
  CHECK(every_half.counters.keyframes >= 1.8 * every_second.counters.keyframes);
}

TEST_CASE("filter.keyframe.min_interval_s: never two keyframes closer", "[config][keys][keyframe]") {
  const KeyEffectRun every_frame = runWithKeys({"filter.keyframe.min_translation_m=0.001"});
  CHECK(shortestSpacingS(every_frame) < 0.11);  // the 10 Hz frames
  const KeyEffectRun spaced = runWithKeys({"filter.keyframe.min_translation_m=0.001", "filter.keyframe.min_interval_s=0.25"});
  CHECK(shortestSpacingS(spaced) >= 0.25);
  CHECK(spaced.counters.keyframes < 0.5 * every_frame.counters.keyframes);
}

TEST_CASE("filter.keyframe.max_still_interval_s: a parked robot still makes a keyframe this often", "[config][keys][keyframe]") {
  auto parkedKeyframes = [](const KeyEffectRun& r) {
    return std::count_if(r.estimates.begin(), r.estimates.end(), [](const KeyframeEstimate& e) {
      return e.reason == KeyframeReason::kMaxInterval && parkedAt(e.t_ns);
    });
  };
  // At rest until 3 s, after the first keyframe at 1.1 s: none more at 30 s, one each 0.5 s.
  CHECK(parkedKeyframes(runWithKeys({})) == 1);
  CHECK(parkedKeyframes(runWithKeys({"filter.keyframe.max_still_interval_s=0.5"})) == 4);
}
