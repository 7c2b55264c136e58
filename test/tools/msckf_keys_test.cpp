// The `filter.msckf:` keys and camera.pixel_noise_sigma from the YAML to the
// MSCKF updates of the estimator over the first 20 s of `short`
// (support/key_effect_run.h; docs/config_audit.md).
#include <catch2/catch.hpp>

#include <algorithm>

#include "support/key_effect_run.h"

using namespace skidvio;
using test::KeyEffectRun;
using test::runWithKeys;

namespace {

long sumOver(const KeyEffectRun& r, int MsckfStats::*count) {
  long n = 0;
  for (const KeyframeEstimate& e : r.estimates) n += e.msckf.*count;
  return n;
}

int mostPerUpdate(const KeyEffectRun& r) {
  int n = 0;
  for (const KeyframeEstimate& e : r.estimates) n = std::max(n, e.msckf.used);
  return n;
}

}  // namespace

TEST_CASE("filter.msckf.max_features and min_observations: which tracks an update takes", "[config][keys][msckf]") {
  const KeyEffectRun base = runWithKeys({});
  REQUIRE(mostPerUpdate(base) > 8);
  CHECK(mostPerUpdate(runWithKeys({"filter.msckf.max_features=5"})) == 5);
  const KeyEffectRun long_tracks = runWithKeys({"filter.msckf.min_observations=6"});
  CHECK(sumOver(long_tracks, &MsckfStats::too_short) > 1.5 * sumOver(base, &MsckfStats::too_short));
}

TEST_CASE("filter.msckf.chi2_multiplier and camera.pixel_noise_sigma: the feature gate", "[config][keys][msckf]") {
  const long gated = runWithKeys({}).counters.msckf_gated_out;
  REQUIRE(gated > 20);
  CHECK(runWithKeys({"filter.msckf.chi2_multiplier=0.05"}).counters.msckf_gated_out > 5 * gated);
  // A pixel noise 5x below the simulated one: the reprojection errors look too large.
  CHECK(runWithKeys({"camera.pixel_noise_sigma=0.2"}).counters.msckf_gated_out > 5 * gated);
}

TEST_CASE("filter.msckf triangulation keys: depth range, depth to baseline, reprojection error", "[config][keys][msckf]") {
  const long failed = runWithKeys({}).counters.msckf_triangulation_failed;
  REQUIRE(failed > 100);
  for (const std::string key : {"filter.msckf.min_depth_m=5", "filter.msckf.max_depth_m=3",
                                "filter.msckf.max_depth_to_baseline=2", "filter.msckf.max_reprojection_error=0.0005"}) {
    INFO(key);
    CHECK(runWithKeys({key}).counters.msckf_triangulation_failed > 1.2 * failed);
  }
}

TEST_CASE("filter.msckf.fej_reset_correction_m: which clones get their first estimate moved", "[config][keys][msckf][fej]") {
  const long every = sumOver(runWithKeys({}), &MsckfStats::fej_resets);  // 0: every clone at every update
  const long corrected = sumOver(runWithKeys({"filter.msckf.fej_reset_correction_m=0.01"}), &MsckfStats::fej_resets);
  CHECK(every > 1000);
  CHECK(corrected > 0);
  CHECK(corrected < every / 4);
  CHECK(sumOver(runWithKeys({"filter.msckf.fej_reset_correction_m=-1"}), &MsckfStats::fej_resets) == 0);
}
