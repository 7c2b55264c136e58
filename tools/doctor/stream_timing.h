#pragma once
/// The measured timing of one sensor stream (docs/doctor.md "Rates"): the
/// rate from the median spacing (robust to gaps and bursts), the jitter, and
/// the gaps.
#include <cstddef>
#include <vector>

#include "core/types.h"

namespace skidvio {

/// A gap between two consecutive samples.
struct StreamGap {
  TimeNs t_ns = 0;        ///< stamp of the sample before the gap
  double length_s = 0.0;  ///< spacing to the next sample
};

struct StreamTiming {
  std::size_t samples = 0;
  double span_s = 0.0;              ///< first to last stamp
  double median_spacing_s = 0.0;
  double rate_hz = 0.0;             ///< 1 / median spacing
  double mean_rate_hz = 0.0;        ///< (samples - 1) / span: lower than rate_hz when samples are missing
  double spacing_p5_ratio = 0.0;    ///< 5th percentile of the spacing / median spacing
  double spacing_p95_ratio = 0.0;   ///< 95th percentile of the spacing / median spacing
  std::size_t gaps_over_2x = 0;     ///< spacings longer than twice the median
  std::vector<StreamGap> largest_gaps;  ///< the longest spacings, longest first

  /// Relative difference of the measured rate from `expected_hz` (0.1 = 10 % faster).
  double rateError(double expected_hz) const { return rate_hz / expected_hz - 1.0; }
};

/// Timing of the strictly increasing `stamps`; with fewer than two stamps
/// only `samples` is set. Keeps the `max_gaps` longest spacings.
StreamTiming measureStreamTiming(const std::vector<TimeNs>& stamps, std::size_t max_gaps = 3);

}  // namespace skidvio
