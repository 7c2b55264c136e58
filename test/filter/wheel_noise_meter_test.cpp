#include <catch2/catch.hpp>

#include <cmath>
#include <deque>
#include <random>

#include "filter/wheel_noise_meter.h"

using namespace skidvio;

namespace {

// Track speeds of a robot accelerating and weaving (what the second
// difference must cancel), at rate_hz, plus noise from `noise(i)`.
template <class Noise>
WheelNoiseMeter meterOver(double rate_hz, int n, Noise noise) {
  WheelNoiseMeter meter;
  for (int i = 0; i < n; ++i) {
    const double t = i / rate_hz;
    const double v = 0.3 * t + 0.2 * std::sin(0.5 * t);
    const Vec2 e = noise(i);
    meter.add({fromSeconds(t), v + e(0), 0.9 * v + e(1)});
  }
  return meter;
}

}  // namespace

TEST_CASE("wheel noise meter: the white density of the stream, the motion cancelled", "[odometry]") {
  for (double rate_hz : {10.0, 100.0}) {
    INFO("rate " << rate_hz << " Hz");
    const double density = 5e-3;
    std::mt19937 rng(4);
    std::normal_distribution<double> normal(0.0, density * std::sqrt(rate_hz));
    const WheelNoiseMeter meter = meterOver(rate_hz, 2000, [&](int) { return Vec2(normal(rng), normal(rng)); });
    REQUIRE(meter.density());
    CHECK(*meter.density() == Approx(density).epsilon(0.12));
  }
  // Noise-free speeds: no noise, whatever the motion.
  CHECK(*meterOver(100.0, 500, [](int) { return Vec2::Zero(); }).density() < 1e-6);
}

TEST_CASE("wheel noise meter: smoothed speeds carry little white noise", "[odometry]") {
  // A controller's 1 s moving average at 10 Hz (the Husky bag's odometry)
  // of white noise 3x the simulator's: most of it is gone.
  const double density = 1.6e-2, rate_hz = 10.0;
  std::mt19937 rng(5);
  std::normal_distribution<double> normal(0.0, density * std::sqrt(rate_hz));
  std::deque<Vec2> recent;
  const WheelNoiseMeter meter = meterOver(rate_hz, 2000, [&](int) {
    recent.push_back(Vec2(normal(rng), normal(rng)));
    if (recent.size() > 10) recent.pop_front();
    Vec2 sum = Vec2::Zero();
    for (const Vec2& e : recent) sum += e;
    return Vec2(sum / static_cast<double>(recent.size()));
  });
  REQUIRE(meter.density());
  CHECK(*meter.density() < 0.25 * density);
}

TEST_CASE("wheel noise meter: no estimate from too few samples, gaps skipped", "[odometry]") {
  WheelNoiseMeter meter;
  for (int i = 0; i < 10; ++i) meter.add({fromSeconds(0.01 * i), 1.0, 1.0});
  CHECK_FALSE(meter.density());
  // Constant speeds with a jump at each gap: the triples across a gap are
  // skipped, the one just after it is outvoted by the median.
  WheelNoiseMeter gappy;
  double t = 0.0;
  for (int i = 0; i < 400; ++i) {
    t += (i % 20 == 0) ? 0.5 : 0.01;
    gappy.add({fromSeconds(t), i % 20 == 0 ? 1.5 : 1.0, 1.0});
  }
  REQUIRE(gappy.density());
  CHECK(*gappy.density() < 1e-9);
}
