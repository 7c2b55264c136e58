#include "core/sample_spacing.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace skidvio {

SampleSpacing::SampleSpacing(double configured_rate_hz) : configured_rate_hz_(configured_rate_hz) {
  if (!std::isfinite(configured_rate_hz) || configured_rate_hz <= 0.0)
    throw std::invalid_argument("SampleSpacing: the configured rate must be positive");
  spacing_s_ = 1.0 / configured_rate_hz;
}

bool SampleSpacing::add(TimeNs t_ns) {
  const double spacing_before = spacing_s_;
  const bool measured_before = measured();
  if (has_last_ && t_ns > last_ns_) {
    intervals_[next_] = toSeconds(t_ns - last_ns_);
    next_ = (next_ + 1) % kWindow;
    count_ = std::min(count_ + 1, kWindow);
    // The median moves slowly: recomputed every 8 intervals (and at the
    // first measurement), a few hundred operations each time.
    if (count_ >= kMinIntervals && (++since_median_ >= 8 || count_ == kMinIntervals)) {
      since_median_ = 0;
      std::array<double, kWindow> sorted = intervals_;
      auto mid = sorted.begin() + static_cast<std::ptrdiff_t>(count_ / 2);
      std::nth_element(sorted.begin(), mid, sorted.begin() + static_cast<std::ptrdiff_t>(count_));
      spacing_s_ = *mid;
    }
  }
  last_ns_ = t_ns;
  has_last_ = true;
  return spacing_s_ != spacing_before || measured() != measured_before;
}

double SampleSpacing::rateMismatch() const {
  if (!measured()) return 0.0;
  return std::abs(1.0 / (spacing_s_ * configured_rate_hz_) - 1.0);
}

}  // namespace skidvio
