#include <catch2/catch.hpp>

#include <vector>

#include "filter/path_scale_check.h"

using namespace skidvio;

TEST_CASE("path scale check: a window of wheel distance, the band [1/3, 3] on the paths' ratio", "[health]") {
  PathScaleCheck check;  // 10 m windows, ratio 3
  // Steps of 0.25 m of raw wheel distance: 40 fill a window exactly.
  // A healthy estimate, 0.9x the raw wheels (alpha 0.9).
  for (int i = 0; i < 39; ++i) CHECK_FALSE(check.add(0.225, 0.25));
  CHECK_FALSE(check.add(0.225, 0.25));  // the 40th completes the window, inside the band
  CHECK(check.lastRatio() == Approx(0.9));
  // Spinning in place: the mean track speed is ~0, no window completes.
  for (int i = 0; i < 1000; ++i) CHECK_FALSE(check.add(0.001, 0.0));
  // A collapsed estimate, 0.1x: the window (with the spin's 1 m) ends at (1 + 1) / 10.
  for (int i = 0; i < 39; ++i) CHECK_FALSE(check.add(0.025, 0.25));
  CHECK(check.add(0.025, 0.25));
  CHECK(check.lastRatio() == Approx(0.2));
  // And one that runs away, 4x.
  for (int i = 0; i < 39; ++i) CHECK_FALSE(check.add(1.0, 0.25));
  CHECK(check.add(1.0, 0.25));
  CHECK(check.lastRatio() == Approx(4.0));
}

TEST_CASE("raw wheel distance: the mean track speed held from each sample to the next, clipped to the interval",
          "[health]") {
  const std::vector<WheelSample> w = {{0, 1.0, 1.0}, {fromSeconds(1.0), -0.5, -0.3}, {fromSeconds(2.0), 2.0, 0.0}};
  CHECK(rawWheelDistance(w, 0, fromSeconds(2.0)) == Approx(1.0 + 0.4));
  CHECK(rawWheelDistance(w, fromSeconds(0.5), fromSeconds(1.5)) == Approx(0.5 + 0.2));
  // A spin in place (the tracks opposite) drives no distance.
  CHECK(rawWheelDistance({{0, 1.0, -1.0}, {fromSeconds(1.0), 1.0, -1.0}}, 0, fromSeconds(1.0)) == Approx(0.0));
}
