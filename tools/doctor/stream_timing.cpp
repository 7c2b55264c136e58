#include "tools/doctor/stream_timing.h"

#include <algorithm>
#include <numeric>

#include "tools/doctor/sample_statistics.h"

namespace skidvio {

StreamTiming measureStreamTiming(const std::vector<TimeNs>& stamps, std::size_t max_gaps) {
  StreamTiming timing;
  timing.samples = stamps.size();
  if (stamps.size() < 2) return timing;
  std::vector<double> spacing_s(stamps.size() - 1);
  for (std::size_t i = 0; i + 1 < stamps.size(); ++i) spacing_s[i] = toSeconds(stamps[i + 1] - stamps[i]);
  timing.span_s = toSeconds(stamps.back() - stamps.front());
  timing.median_spacing_s = medianOf(spacing_s);
  timing.rate_hz = timing.median_spacing_s > 0.0 ? 1.0 / timing.median_spacing_s : 0.0;
  timing.mean_rate_hz = timing.span_s > 0.0 ? static_cast<double>(stamps.size() - 1) / timing.span_s : 0.0;
  if (timing.median_spacing_s > 0.0) {
    timing.spacing_p5_ratio = quantileOf(spacing_s, 0.05) / timing.median_spacing_s;
    timing.spacing_p95_ratio = quantileOf(spacing_s, 0.95) / timing.median_spacing_s;
  }
  timing.gaps_over_2x = static_cast<std::size_t>(std::count_if(
      spacing_s.begin(), spacing_s.end(), [&](double s) { return s > 2.0 * timing.median_spacing_s; }));

  std::vector<std::size_t> order(spacing_s.size());
  std::iota(order.begin(), order.end(), 0);
  const std::size_t kept = std::min(max_gaps, order.size());
  std::partial_sort(order.begin(), order.begin() + static_cast<long>(kept), order.end(),
                    [&](std::size_t a, std::size_t b) { return spacing_s[a] > spacing_s[b]; });
  for (std::size_t k = 0; k < kept; ++k) timing.largest_gaps.push_back({stamps[order[k]], spacing_s[order[k]]});
  return timing;
}

}  // namespace skidvio
