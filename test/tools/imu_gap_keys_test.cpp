// The `filter.imu_gap:` keys from the YAML to the estimator over the first
// 20 s of `short` with the IMU silent from 8 s to 9 s, on the straight
// (support/key_effect_run.h; docs/config_audit.md).
#include <catch2/catch.hpp>

#include "support/key_effect_run.h"

using namespace skidvio;
using test::KeyEffectRun;
using test::runWithKeys;

namespace {

const sim::SimulatedData& withImuGap() {
  static const sim::SimulatedData data = [] {
    sim::SimulatedData d = test::shortStart();
    std::vector<ImuSample> kept;
    for (const ImuSample& s : d.imu)
      if (s.t_ns < fromSeconds(8.0) || s.t_ns >= fromSeconds(9.0)) kept.push_back(s);
    d.imu = kept;
    return d;
  }();
  return data;
}

// The first keyframe made across the gap.
const KeyframeEstimate& overTheGap(const KeyEffectRun& r) {
  for (const KeyframeEstimate& e : r.estimates)
    if (e.t_ns >= fromSeconds(8.0)) return e;
  FAIL("no keyframe after the gap");
  return r.estimates.back();
}

}  // namespace

TEST_CASE("filter.imu_gap.max_gap_spacings: the spacing that counts as a gap, in measured spacings", "[config][keys][imu_gap]") {
  CHECK(runWithKeys({}).counters.imu_gaps == 0);
  CHECK(runWithKeys({}, withImuGap()).counters.imu_gaps == 1);
  // Half a spacing: every step of the 200 Hz IMU is a gap.
  CHECK(runWithKeys({"filter.imu_gap.max_gap_spacings=0.5"}).counters.imu_gaps > 100);
  // (imu_gap.max_gap_s, the fixed limit: test/tools/sensor_rates_sim_test.cpp.)
}

TEST_CASE("filter.imu_gap.roll_pitch_per_sqrt_m and manifold: the tilt constraints across a gap", "[config][keys][imu_gap]") {
  const KeyEffectRun base = runWithKeys({}, withImuGap());
  const KeyEffectRun rough = runWithKeys({"filter.imu_gap.roll_pitch_per_sqrt_m=0.2"}, withImuGap());
  const KeyEffectRun usual = runWithKeys({"filter.imu_gap.roll_pitch_per_sqrt_m=0"}, withImuGap());  // odometry's 0.005
  const double roll_var = overTheGap(base).P_O(0, 0);
  CHECK(overTheGap(rough).P_O(0, 0) > 10.0 * roll_var);
  CHECK(overTheGap(usual).P_O(0, 0) < 0.5 * roll_var);

  // Off (the default), the clone over the gap gets no manifold update.
  CHECK(overTheGap(base).manifold.outcome == ManifoldUpdateOutcome::kDisabled);
  const KeyEffectRun manifold = runWithKeys({"filter.imu_gap.manifold=true"}, withImuGap());
  CHECK(overTheGap(manifold).manifold.outcome == ManifoldUpdateOutcome::kApplied);
  CHECK(manifold.counters.manifold_applied > base.counters.manifold_applied);
}

TEST_CASE("filter.imu_gap.sigma_gyro and sigma_accel: the process noise the gap adds, (sigma L)^2", "[config][keys][imu_gap]") {
  std::vector<ImuSample> samples;  // at rest, 200 Hz, silent from 1 s to 2 s
  for (int i = 0; i <= 600; ++i)
    if (i <= 200 || i >= 400) samples.push_back({i * 5'000'000LL, Vec3::Zero(), Vec3(0.0, 0.0, 9.81)});
  auto gapNoise = [&](const std::vector<std::string>& overrides) {
    ImuPropagator propagator(test::simRobotConfig(overrides).filter.propagation);
    propagator.setMaxGapS(0.025);  // as the estimator sets it from 5 spacings
    const ImuState x;
    return propagator.propagateImu(x, x, samples, fromSeconds(0.5), fromSeconds(2.5)).Qd;
  };
  const Mat15 base = gapNoise({});
  const Mat15 gyro = gapNoise({"filter.imu_gap.sigma_gyro=2"});
  const Mat15 accel = gapNoise({"filter.imu_gap.sigma_accel=8"});
  // Over L = 1 s the rotation variance grows by sigma^2 per axis: 2^2 - 0.5^2.
  CHECK((gyro - base)(ImuErr::kTheta, ImuErr::kTheta) == Approx(4.0 - 0.25).epsilon(1e-6));
  CHECK((accel - base)(ImuErr::kTheta, ImuErr::kTheta) == Approx(0.0).margin(1e-15));
  CHECK((accel - base)(ImuErr::kVel, ImuErr::kVel) == Approx(64.0 - 4.0).epsilon(1e-6));
}
