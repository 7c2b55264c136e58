#include "tools/run/latency_histogram.h"

#include <algorithm>
#include <cmath>

namespace skidvio {

void LatencyHistogram::add(double ms) {
  if (!std::isfinite(ms)) return;
  ms = std::max(ms, 0.0);
  const double bin = std::floor(ms / bin_ms_);
  ++bins_[bin >= kBins ? kBins : static_cast<std::size_t>(bin)];
  ++count_;
  total_ms_ += ms;
  max_ms_ = std::max(max_ms_, ms);
}

double LatencyHistogram::quantileMs(double q) const {
  if (count_ == 0) return 0.0;
  // The smallest bin whose cumulative count reaches ceil(q * n) items.
  const long wanted = std::max(1L, static_cast<long>(std::ceil(std::clamp(q, 0.0, 1.0) * static_cast<double>(count_))));
  long seen = 0;
  for (int b = 0; b < kBins; ++b) {
    seen += bins_[static_cast<std::size_t>(b)];
    if (seen >= wanted) return std::min((b + 1) * bin_ms_, max_ms_);
  }
  return max_ms_;
}

}  // namespace skidvio
