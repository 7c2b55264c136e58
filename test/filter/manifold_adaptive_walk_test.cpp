#include <catch2/catch.hpp>

#include <random>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "core/config_reader.h"
#include "filter/estimator_config.h"
#include "filter/manifold_adaptive_walk.h"

using namespace skidvio;

namespace {

/// A residual whose statistic e = r^T (HPH + R_t)^-1 r / 3 is `e` for a
/// diagonal HPH + R_t (all of it on the height row).
Vec3 residualWithStatistic(double e, const Mat3& C) { return Vec3(std::sqrt(3.0 * e * C(0, 0)), 0.0, 0.0); }

}  // namespace

TEST_CASE("manifold adaptive walk: the statistic is the windowed mean of r^T (HPH + R_t)^-1 r / 3", "[manifold]") {
  ManifoldAdaptiveWalkOptions o;
  o.window = 4;
  o.noise_position_m = 0.003;
  o.noise_normal_rad = 0.004;
  o.threshold = 1e6;  // never exceeded here
  ManifoldAdaptiveWalk walk(o);
  CHECK(walk.statistic() == 0.0);
  // A full (non-diagonal) HPH: the statistic uses HPH + diag(0.003^2, 0.004^2, 0.004^2).
  Mat3 L;
  L << 0.010, 0.0, 0.0, 0.002, 0.005, 0.0, -0.001, 0.003, 0.004;
  const Mat3 HPH = L * L.transpose();
  const Mat3 C = HPH + Vec3(9e-6, 16e-6, 16e-6).asDiagonal().toDenseMatrix();
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 0.01);
  std::vector<double> e;
  for (int i = 0; i < 7; ++i) {
    const Vec3 r(n(rng), n(rng), n(rng));
    e.push_back(r.dot(C.inverse() * r) / 3.0);
    walk.addClone(r, HPH, 0.2);
    // Mean of the last min(i + 1, 4) values: the ring forgets older clones.
    double sum = 0.0;
    int count = 0;
    for (int k = i; k >= 0 && count < o.window; --k, ++count) sum += e[static_cast<std::size_t>(k)];
    CHECK(walk.statistic() == Approx(sum / count).epsilon(1e-12));
  }
  CHECK(walk.exceedanceCount() == 0);
}

TEST_CASE("manifold adaptive walk: full walk at the start and on changing terrain, min_scale on a plane",
          "[manifold]") {
  ManifoldAdaptiveWalkOptions o;
  o.window = 5;
  o.threshold = 1.0;
  o.hold_m = 10.0;
  o.min_scale = 1e-3;
  ManifoldAdaptiveWalk walk(o);
  const Mat3 HPH = Vec3(1e-4, 4e-6, 4e-6).asDiagonal();
  const Mat3 C = HPH + Vec3(4e-6, 4e-6, 4e-6).asDiagonal().toDenseMatrix();  // defaults: 2 mm, 2 mrad
  // At the start the ground is unknown: scale 1 until hold_m is driven with small innovations.
  CHECK(walk.scale() == 1.0);
  for (int i = 0; i < 39; ++i) {  // 9.75 m
    walk.addClone(residualWithStatistic(0.2, C), HPH, 0.25);
    CHECK(walk.scale() == 1.0);
  }
  walk.addClone(residualWithStatistic(0.2, C), HPH, 0.25);  // 10 m
  CHECK(walk.scale() == o.min_scale);
  CHECK(walk.statistic() == Approx(0.2));
  // Standing still (distance 0) does not bring the walk back.
  for (int i = 0; i < 20; ++i) walk.addClone(residualWithStatistic(0.2, C), HPH, 0.0);
  CHECK(walk.scale() == o.min_scale);
  // A curving stretch: one clone far above its covariance lifts the mean of 5 above 1 at once.
  walk.addClone(residualWithStatistic(6.0, C), HPH, 0.25);  // mean (4 * 0.2 + 6) / 5 = 1.36
  CHECK(walk.statistic() == Approx(1.36));
  CHECK(walk.scale() == 1.0);
  CHECK(walk.exceedanceCount() == 1);
  // Small innovations again: the large one stays in the window for 4 more
  // clones (each still an exceedance: mean >= (6 + 4 * 0.1) / 5), then the
  // scale is held at 1 for hold_m after the last exceedance and drops.
  for (int i = 0; i < 4; ++i) walk.addClone(residualWithStatistic(0.1, C), HPH, 0.5);
  CHECK(walk.exceedanceCount() == 5);
  for (int i = 0; i < 19; ++i) {  // 9.5 m after the last exceedance
    walk.addClone(residualWithStatistic(0.1, C), HPH, 0.5);
    CHECK(walk.scale() == 1.0);
  }
  CHECK(walk.statistic() == Approx(0.1));
  walk.addClone(residualWithStatistic(0.1, C), HPH, 0.5);  // 10 m
  CHECK(walk.scale() == o.min_scale);
  // A statistic just below the threshold is not an exceedance.
  for (int i = 0; i < o.window; ++i) walk.addClone(residualWithStatistic(0.99, C), HPH, 0.5);
  CHECK(walk.statistic() == Approx(0.99));
  CHECK(walk.scale() == o.min_scale);
}

TEST_CASE("manifold adaptive walk: a non-finite residual is no evidence, bad options throw", "[manifold]") {
  ManifoldAdaptiveWalkOptions o;
  o.window = 3;
  ManifoldAdaptiveWalk walk(o);
  const Mat3 HPH = Mat3::Identity() * 1e-4;
  walk.addClone(Vec3(std::nan(""), 0.0, 0.0), HPH, 0.2);
  CHECK(walk.statistic() == 0.0);
  CHECK(walk.exceedanceCount() == 0);

  const auto throwsWith = [](auto change) {
    ManifoldAdaptiveWalkOptions bad;
    change(bad);
    CHECK_THROWS_AS(ManifoldAdaptiveWalk(bad), std::invalid_argument);
  };
  throwsWith([](ManifoldAdaptiveWalkOptions& b) { b.window = 0; });
  throwsWith([](ManifoldAdaptiveWalkOptions& b) { b.noise_position_m = 0.0; });
  throwsWith([](ManifoldAdaptiveWalkOptions& b) { b.noise_normal_rad = -1.0; });
  throwsWith([](ManifoldAdaptiveWalkOptions& b) { b.threshold = 0.0; });
  throwsWith([](ManifoldAdaptiveWalkOptions& b) { b.hold_m = 0.0; });
  throwsWith([](ManifoldAdaptiveWalkOptions& b) { b.min_scale = 0.0; });
  throwsWith([](ManifoldAdaptiveWalkOptions& b) { b.min_scale = 1.5; });
}

TEST_CASE("manifold adaptive walk: YAML keys under filter.manifold.adaptive_walk", "[manifold]") {
  const YAML::Node root = YAML::Load(
      "manifold:\n"
      "  adaptive_walk:\n"
      "    enabled: false\n"
      "    window: 7\n"
      "    noise_position_m: 0.004\n"
      "    noise_normal_rad: 0.005\n"
      "    threshold: 2.5\n"
      "    hold_m: 33\n"
      "    min_scale: 0.01\n");
  ConfigReader in(root, "test.yaml");
  EstimatorOptions o;
  readEstimatorOptions(in, o);
  const ManifoldAdaptiveWalkOptions& a = o.manifold.adaptive_walk;
  CHECK_FALSE(a.enabled);
  CHECK(a.window == 7);
  CHECK(a.noise_position_m == 0.004);
  CHECK(a.noise_normal_rad == 0.005);
  CHECK(a.threshold == 2.5);
  CHECK(a.hold_m == 33.0);
  CHECK(a.min_scale == 0.01);

  const YAML::Node bad = YAML::Load("manifold:\n  adaptive_walk:\n    min_scale: 0\n");
  ConfigReader bad_in(bad, "bad.yaml");
  EstimatorOptions b;
  CHECK_THROWS_WITH(readEstimatorOptions(bad_in, b), Catch::Contains("bad.yaml") && Catch::Contains("min_scale"));
}
