// Rates, jitter and gaps of a stream (tools/doctor/stream_timing.h) and the
// still periods (tools/doctor/still_periods.h) of synthetic streams.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "tools/doctor/still_periods.h"
#include "tools/doctor/stream_timing.h"

using namespace skidvio;

TEST_CASE("doctor stream timing: rate, gaps and the largest gap are counted right", "[doctor]") {
  std::vector<TimeNs> stamps;
  for (int k = 0; k < 1000; ++k) {
    if (k == 100 || k == 500 || k == 501 || k == 502 || k == 800) continue;  // 3 gaps: 20, 40 and 20 ms
    stamps.push_back(10'000'000LL * k);
  }
  const StreamTiming t = measureStreamTiming(stamps);
  CHECK(t.samples == 995);
  CHECK(t.rate_hz == Approx(100.0));
  CHECK(t.median_spacing_s == Approx(0.01));
  CHECK(t.mean_rate_hz == Approx(994.0 / 9.99));
  CHECK(t.gaps_over_2x == 1);  // only the 40 ms gap is longer than 2x the median
  REQUIRE(t.largest_gaps.size() == 3);
  CHECK(t.largest_gaps[0].length_s == Approx(0.04));
  CHECK(t.largest_gaps[0].t_ns == 10'000'000LL * 499);
  CHECK(t.largest_gaps[1].length_s == Approx(0.02));
  CHECK(t.spacing_p5_ratio == Approx(1.0));
  CHECK(t.rateError(125.0) == Approx(-0.2));
}

TEST_CASE("doctor stream timing: jitter shows in the spacing percentiles", "[doctor]") {
  // Stamps jittered uniformly by +-2 ms about a 10 ms grid: spacings 6..14 ms, triangular.
  std::mt19937 rng(3);
  std::uniform_int_distribution<TimeNs> jitter(-2'000'000, 2'000'000);
  std::vector<TimeNs> stamps;
  for (int k = 0; k < 1000; ++k) stamps.push_back(10'000'000LL * (k + 1) + jitter(rng));
  const StreamTiming t = measureStreamTiming(stamps);
  CHECK(t.rate_hz == Approx(100.0).epsilon(0.03));
  CHECK(t.spacing_p5_ratio == Approx(0.73).margin(0.05));
  CHECK(t.spacing_p95_ratio == Approx(1.27).margin(0.05));
  CHECK(t.gaps_over_2x == 0);
}

TEST_CASE("doctor still periods: a 4 s stop between drives is found", "[doctor]") {
  // Drive, stop from 10 s to 14 s, drive again; the IMU vibrates while driving.
  std::vector<ImuSample> imu;
  std::vector<WheelSample> wheels;
  const auto moving = [](double t) { return t < 10.0 || t > 14.0; };
  for (int k = 0; k < 20 * 200; ++k) {
    ImuSample s;
    s.t_ns = 5'000'000LL * k;
    const double t = toSeconds(s.t_ns);
    const double shake = moving(t) ? 0.5 * std::sin(2.0 * M_PI * 17.0 * t) : 1e-3 * std::sin(2.0 * M_PI * 31.0 * t);
    s.w_m = Vec3(0.0, 0.0, moving(t) ? 0.2 : 0.0) + Vec3::Constant(0.1 * shake);
    s.a_m = Vec3(shake, 0.0, 9.81);
    imu.push_back(s);
  }
  for (int k = 0; k < 20 * 100; ++k) {
    WheelSample s;
    s.t_ns = 10'000'000LL * k;
    const double v = moving(toSeconds(s.t_ns)) ? 1.0 : 0.0;
    s.v_left = v;
    s.v_right = v;
    wheels.push_back(s);
  }
  const std::vector<StillPeriod> periods = findStillPeriods(imu, wheels, StillPeriodOptions{});
  REQUIRE(periods.size() == 1);
  CHECK(toSeconds(periods[0].begin_ns) == Approx(10.0).margin(0.3));
  CHECK(toSeconds(periods[0].end_ns) == Approx(14.0).margin(0.3));
  CHECK(periods[0].filter_still_share > 0.9);
  CHECK(inStillPeriod(periods, fromSeconds(12.0)));
  CHECK_FALSE(inStillPeriod(periods, fromSeconds(5.0)));
}
