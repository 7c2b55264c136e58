// The `filter.odometry:` keys from the YAML to the estimator's odometry
// updates over the first 20 s of `short`, whose slips and terrain changes
// make the gate reject and release xi (support/key_effect_run.h;
// docs/config_audit.md).
#include <catch2/catch.hpp>

#include <optional>

#include "support/key_effect_run.h"

using namespace skidvio;
using test::KeyEffectRun;
using test::runWithKeys;

namespace {

// The first keyframe whose estimate satisfies `pred`.
template <class Pred>
std::optional<KeyframeEstimate> first(const KeyEffectRun& r, Pred pred) {
  for (const KeyframeEstimate& e : r.estimates)
    if (pred(e)) return e;
  return std::nullopt;
}

std::optional<KeyframeEstimate> firstStep(const KeyEffectRun& r) {
  return first(r, [](const KeyframeEstimate& e) { return e.odometry.xi_step; });
}

std::optional<KeyframeEstimate> firstRelease(const KeyEffectRun& r) {
  return first(r, [](const KeyframeEstimate& e) { return e.odometry.outcome == OdometryUpdateOutcome::kAppliedAfterXiRelease; });
}

}  // namespace

TEST_CASE("filter.odometry.chi2_multiplier scales the odometry gate", "[config][keys][odometry]") {
  const EstimatorCounters base = runWithKeys({}).counters;
  REQUIRE(base.odometry_gated_out > 5);
  CHECK(runWithKeys({"filter.odometry.chi2_multiplier=0.1"}).counters.odometry_gated_out > 3 * base.odometry_gated_out);
  CHECK(runWithKeys({"filter.odometry.chi2_multiplier=100"}).counters.odometry_gated_out == 0);
}

TEST_CASE("filter.odometry.max_sample_gap_spacings: wheel spacings that skip an interval", "[config][keys][odometry]") {
  CHECK(runWithKeys({}).counters.odometry_gaps == 0);
  // Half a spacing: every interval of the 100 Hz wheels has a gap.
  const EstimatorCounters c = runWithKeys({"filter.odometry.max_sample_gap_spacings=0.5"}).counters;
  CHECK(c.odometry_gaps > 80);
  CHECK(c.odometry_applied == 0);
  // (odometry.max_sample_gap_s, the fixed limit: test/tools/sensor_rates_sim_test.cpp.)
}

TEST_CASE("filter.odometry.release_xi_after_rejections and xi_release_sigma: xi let free on a terrain change",
          "[config][keys][odometry]") {
  const KeyEffectRun base = runWithKeys({});
  REQUIRE(base.counters.xi_releases > 2);
  CHECK(runWithKeys({"filter.odometry.release_xi_after_rejections=0"}).counters.xi_releases == 0);
  // A zero release sigma cannot make a rejected interval acceptable: never released.
  CHECK(runWithKeys({"filter.odometry.xi_release_sigma=[0,0,0,0,0]"}).counters.xi_releases == 0);
  // Twice the release sigma: xi is left looser after the same release.
  const KeyEffectRun wide = runWithKeys({"filter.odometry.xi_release_sigma=[0.04,0.1,0.1,0.1,0.1]"});
  const std::optional<KeyframeEstimate> a = firstRelease(base), b = firstRelease(wide);
  REQUIRE(a);
  REQUIRE(b);
  REQUIRE(a->t_ns == b->t_ns);
  CHECK(b->xi_sigma(XiIndex::Y_l) > 1.5 * a->xi_sigma(XiIndex::Y_l));
  CHECK(b->xi_sigma(XiIndex::alpha_l) > 1.3 * a->xi_sigma(XiIndex::alpha_l));
}

TEST_CASE("filter.odometry.xi_step.window_s turns the terrain-step detector on", "[config][keys][odometry][xi_step]") {
  const char* step = "wheels biased along xi over the step window";
  CHECK(test::eventsContaining(runWithKeys({}).events, step) == 0);  // 0: off
  CHECK(test::eventsContaining(runWithKeys({"filter.odometry.xi_step.window_s=4"}).events, step) > 0);
  // In the ordinary modes xi is not estimated: no detector (nor release).
  CHECK(test::eventsContaining(runWithKeys({"filter.odometry.xi_step.window_s=4", "filter.mode=ordinary"}).events, step) == 0);
}

TEST_CASE("filter.odometry.xi_step keys: when the detector declares a step and what the step inflates",
          "[config][keys][odometry][xi_step]") {
  const std::string on = "filter.odometry.xi_step.window_s=4";
  auto with = [&](const std::string& key) { return runWithKeys({on, key}); };
  const KeyEffectRun base = runWithKeys({on});
  const std::optional<KeyframeEstimate> step = firstStep(base);
  REQUIRE(step);
  constexpr int a_r = XiIndex::alpha_r, Y_r = XiIndex::Y_r;
  // What is declared: every block's score, the window statistic's probability, the weight of outliers.
  CHECK_FALSE(firstStep(with("filter.odometry.xi_step.min_block_z=1e6")));
  const std::optional<KeyframeEstimate> likely = firstStep(with("filter.odometry.xi_step.probability=0.5"));
  REQUIRE(likely);
  CHECK(likely->t_ns < step->t_ns);
  const std::optional<KeyframeEstimate> robust = firstStep(with("filter.odometry.xi_step.huber=0.5"));
  REQUIRE(robust);
  CHECK(robust->odometry.xi_step_decision.statistic < 0.8 * step->odometry.xi_step_decision.statistic);
  // What is tested and inflated: the alphas only, or all of xi.
  CHECK(step->odometry.xi_step_decision.shift_z(Y_r) == 0.0);
  const std::optional<KeyframeEstimate> all = firstStep(with("filter.odometry.xi_step.alphas_only=false"));
  REQUIRE(all);
  REQUIRE(all->t_ns == step->t_ns);
  CHECK(std::abs(all->odometry.xi_step_decision.shift_z(Y_r)) > 3.0);
  CHECK(all->xi_sigma(Y_r) > 1.2 * step->xi_sigma(Y_r));
  // How much: alpha_r's shift is 5.5 of its sigmas; inflated by (scale x shift)^2, only at min_shift_z sigmas.
  for (const std::string key : {"filter.odometry.xi_step.min_shift_z=1e6", "filter.odometry.xi_step.inflation_scale=0.01"}) {
    INFO(key);
    const std::optional<KeyframeEstimate> held = firstStep(with(key));
    REQUIRE(held);
    REQUIRE(held->t_ns == step->t_ns);
    CHECK(held->xi_sigma(a_r) < 0.9 * step->xi_sigma(a_r));
  }
  // (blocks: test/filter/xi_step_detector_test.cpp, "a slip burst is not a step".)
}
