// The streaming resampler (tools/doctor/uniform_signal.h) gives
// resampleLinear's grid value for value: the run measures the wheel time
// offset with it from the files, the doctor from samples in memory.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "tools/doctor/uniform_signal.h"

using namespace skidvio;

namespace {

/// Both resamplings of (t_s, values); NaN compares equal to NaN.
void checkSame(const std::vector<double>& t_s, const std::vector<double>& values, double t0_s, double dt_s,
               std::size_t count, double max_gap_s) {
  LinearResampler streamed(t0_s, dt_s, max_gap_s);
  for (std::size_t i = 0; i < t_s.size(); ++i) streamed.add(t_s[i], values[i]);
  const std::vector<double> a = streamed.take(count);
  const std::vector<double> b = resampleLinear(t_s, values, t0_s, dt_s, count, max_gap_s).values;
  REQUIRE(a.size() == b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    INFO("grid point " << k);
    if (std::isnan(b[k])) {
      CHECK(std::isnan(a[k]));
    } else {
      CHECK(a[k] == b[k]);
    }
  }
}

}  // namespace

TEST_CASE("streaming resampler: resampleLinear's grid value for value", "[doctor][memory]") {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jitter(0.002, 0.009), value(-1.0, 1.0);
  std::vector<double> t_s, values;
  for (double t = 0.5; t < 20.0; t += jitter(rng)) {
    if (t > 7.0 && t < 7.8) continue;  // a gap longer than max_gap_s
    t_s.push_back(t);
    values.push_back(value(rng));
  }
  // Samples exactly on grid points (0.02 s steps from 0.5 s) and the first one on the grid's start.
  t_s.push_back(21.0);
  values.push_back(0.25);
  t_s.push_back(21.04);
  values.push_back(-0.5);
  checkSame(t_s, values, 0.5, 0.02, 1100, 0.5);  // the grid ends past the last sample
  checkSame(t_s, values, 0.5, 0.02, 500, 0.5);   // ... and before it
  checkSame(t_s, values, 0.0, 0.02, 1100, 0.5);  // it starts before the first sample
  checkSame(t_s, values, 0.5, 0.02, 1100, 1.0);  // the gap interpolated over
}

TEST_CASE("streaming resampler: one sample, and none", "[doctor][memory]") {
  checkSame({1.0}, {3.0}, 1.0, 0.1, 3, 0.5);
  checkSame({1.0}, {3.0}, 0.8, 0.1, 5, 0.5);
  checkSame({}, {}, 0.0, 0.1, 4, 0.5);
}
