#include <catch2/catch.hpp>

#include "core/sample_spacing.h"

using namespace skidvio;

TEST_CASE("sample spacing is the configured one until measured, then the running median", "[sampling]") {
  SampleSpacing s(200.0);
  CHECK(s.spacingS() == Approx(0.005));
  CHECK_FALSE(s.measured());
  // A 30 Hz stream with jitter and one long gap: the median ignores both.
  TimeNs t = 0;
  for (int k = 0; k < 40; ++k) {
    s.add(t);
    t += (k % 3 == 0 ? 30'000'000 : 35'000'000) + (k == 20 ? 500'000'000 : 0);
  }
  REQUIRE(s.measured());
  CHECK(s.spacingS() == Approx(0.035));
  // measured 28.6 Hz against 200 Hz: |28.6 / 200 - 1|
  CHECK(s.rateMismatch() == Approx(1.0 - 1.0 / (200.0 * 0.035)));
}

TEST_CASE("sample spacing follows a rate change within its window", "[sampling]") {
  SampleSpacing s(100.0);
  TimeNs t = 0;
  for (int k = 0; k < 100; ++k, t += 10'000'000) s.add(t);
  CHECK(s.spacingS() == Approx(0.01));
  CHECK(s.rateMismatch() == Approx(0.0).margin(1e-9));
  for (int k = 0; k < 100; ++k, t += 100'000'000) s.add(t);
  CHECK(s.spacingS() == Approx(0.1));
}

TEST_CASE("sample spacing ignores repeated stamps and rejects a non-positive rate", "[sampling]") {
  SampleSpacing s(10.0);
  for (int k = 0; k < 20; ++k) {
    s.add(k * 50'000'000LL);
    s.add(k * 50'000'000LL);  // repeated: no zero interval
  }
  CHECK(s.spacingS() == Approx(0.05));
  CHECK_THROWS_AS(SampleSpacing(0.0), std::invalid_argument);
}

TEST_CASE("sample spacing says when its answer changed, so limits are not redone per sample", "[sampling]") {
  SampleSpacing s(100.0);
  int changes = 0;
  for (int k = 0; k < 200; ++k) changes += s.add(k * 10'000'000LL) ? 1 : 0;
  // Once: when the first median (equal to the configured spacing) makes it measured.
  CHECK(changes == 1);
  for (int k = 200; k < 400; ++k) changes += s.add(k * 20'000'000LL) ? 1 : 0;
  CHECK(changes >= 2);
  CHECK(s.spacingS() == Approx(0.02));
}
