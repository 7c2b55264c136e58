#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "tools/sim/wheel_smoothing.h"

using namespace skidvio;
using namespace skidvio::sim;

TEST_CASE("The wheel smoothing turns a step in the true speed into a ramp of the window length", "[sim][wheels]") {
  const double window_s = 0.4;
  CausalMovingAverage average(window_s);
  const TimeNs step_ns = fromSeconds(1e-3), t_step = fromSeconds(1.0);
  // 0 until 1 s, then [1, -2] (pushed every 1 ms, like the simulator's integration steps).
  for (TimeNs t = 0; t <= fromSeconds(2.0); t += step_ns) {
    average.push(t, t <= t_step ? Vec2(0.0, 0.0) : Vec2(1.0, -2.0));
    const double since = toSeconds(t - t_step);
    // The ideal ramp, with the 1 ms linear rise of the sampled step (centre 0.5 ms after the step).
    const double expected = std::clamp((since - 0.5e-3) / window_s, 0.0, 1.0);
    CAPTURE(since);
    if (since <= 0.0) {
      CHECK(average.average().norm() == 0.0);  // causal: nothing before the step moves
    } else if (since >= window_s + 1e-3) {
      CHECK(average.average().x() == Approx(1.0).epsilon(1e-12));
      CHECK(average.average().y() == Approx(-2.0).epsilon(1e-12));
    } else if (since >= 1e-3 && since <= window_s) {
      CHECK(average.average().x() == Approx(expected).margin(1e-9));
      CHECK(average.average().y() == Approx(-2.0 * expected).margin(1e-9));
    }
  }
  // Half way up the ramp at half the window: the lag of the average is half its window.
  CausalMovingAverage b(window_s);
  for (TimeNs t = 0; t <= t_step + fromSeconds(0.2); t += step_ns) b.push(t, t <= t_step ? Vec2::Zero() : Vec2(1.0, 1.0));
  CHECK(b.average().x() == Approx(0.5).margin(2e-3));
}

TEST_CASE("The wheel smoothing of a ramp lags it by half the window, with uneven samples", "[sim][wheels]") {
  const double window_s = 0.25;
  CausalMovingAverage average(window_s);
  // A linear signal is integrated exactly by the piecewise-linear model, whatever the sample spacing.
  TimeNs t = 0;
  for (int k = 0; k < 2000; ++k) {
    t += fromSeconds(k % 3 == 0 ? 1e-3 : 0.37e-3);
    const double ts = toSeconds(t);
    average.push(t, Vec2(2.0 * ts, -ts + 5.0));
    if (ts < window_s + 0.01) continue;
    CHECK(average.average().x() == Approx(2.0 * (ts - 0.5 * window_s)).margin(1e-9));
    CHECK(average.average().y() == Approx(-(ts - 0.5 * window_s) + 5.0).margin(1e-9));
  }
}
