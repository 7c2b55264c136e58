#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "tools/run/latency_histogram.h"

using namespace skidvio;

TEST_CASE("LatencyHistogram quantiles are exact to one bin", "[run][timing]") {
  LatencyHistogram h;
  CHECK(h.quantileMs(0.5) == 0.0);  // empty
  // 1..100 ms in 1 ms steps, shuffled order does not matter to a histogram.
  for (int i = 100; i >= 1; --i) h.add(static_cast<double>(i) - 0.005);
  CHECK(h.count() == 100);
  CHECK(h.totalMs() == Approx(5050.0 - 0.5));
  CHECK(h.maxMs() == Approx(99.995));
  CHECK(h.quantileMs(0.5) == Approx(50.0).margin(LatencyHistogram::kBinMs));
  CHECK(h.quantileMs(0.99) == Approx(99.0).margin(LatencyHistogram::kBinMs));
  CHECK(h.quantileMs(1.0) == Approx(99.995));
  CHECK(h.quantileMs(0.0) == Approx(1.0).margin(LatencyHistogram::kBinMs));
}

TEST_CASE("LatencyHistogram keeps values past its range as the maximum and ignores non-finite ones",
          "[run][timing]") {
  LatencyHistogram h;
  h.add(0.5);
  h.add(250.0);  // beyond the 100 ms range
  h.add(std::numeric_limits<double>::quiet_NaN());
  h.add(-1.0);   // a clock that stepped back counts as zero
  CHECK(h.count() == 3);
  CHECK(h.maxMs() == 250.0);
  CHECK(h.quantileMs(1.0) == 250.0);
  CHECK(h.quantileMs(0.5) == Approx(0.5).margin(LatencyHistogram::kBinMs));
  CHECK(h.quantileMs(0.2) == Approx(0.0).margin(LatencyHistogram::kBinMs));
}

TEST_CASE("latency histogram: a wider bin for latencies beyond 100 ms", "[timing]") {
  LatencyHistogram h(1.0);
  for (double ms : {500.2, 600.5, 700.9}) h.add(ms);
  CHECK(h.binMs() == 1.0);
  CHECK(h.quantileMs(0.5) == Approx(601.0));
  CHECK(h.quantileMs(1.0) == Approx(700.9));  // capped at the maximum
  LatencyHistogram narrow;
  for (double ms : {500.2, 600.5, 700.9}) narrow.add(ms);
  CHECK(narrow.quantileMs(0.5) == Approx(700.9));  // past its 100 ms range: only the maximum is known
}
