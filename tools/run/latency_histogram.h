#pragma once
/// Median and tail of a per-item cost (ms) over a run of any length in fixed
/// memory: counts in 0.01 ms bins up to 100 ms, the exact maximum kept aside.
/// A quantile is exact to the bin width (10 us), enough for costs of ~1 ms.
#include <array>
#include <cstdint>

namespace skidvio {

class LatencyHistogram {
 public:
  /// bin_ms > 0: the bin width, and kBins of them the range (0.01 ms: up to
  /// 100 ms; the node's keyframe latency, which includes its window, 1 ms).
  explicit LatencyHistogram(double bin_ms = kBinMs) : bin_ms_(bin_ms) {}

  void add(double ms);

  long count() const { return count_; }
  double totalMs() const { return total_ms_; }
  double maxMs() const { return max_ms_; }
  /// The q-quantile (q in [0, 1]) as the upper edge of its bin, capped at
  /// the maximum; 0 when empty. Values past the last bin count as the maximum.
  double quantileMs(double q) const;

  static constexpr double kBinMs = 0.01;
  static constexpr int kBins = 10000;
  double binMs() const { return bin_ms_; }

 private:
  double bin_ms_;
  std::array<std::uint32_t, kBins + 1> bins_{};  ///< last bin: >= kBins * bin_ms_
  long count_ = 0;
  double total_ms_ = 0.0;
  double max_ms_ = 0.0;
};

}  // namespace skidvio
