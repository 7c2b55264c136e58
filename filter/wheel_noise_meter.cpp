#include "filter/wheel_noise_meter.h"

#include <algorithm>
#include <cmath>

namespace skidvio {

void WheelNoiseMeter::add(const WheelSample& sample) {
  if (previous_ && before_previous_) {
    const double h1 = toSeconds(previous_->t_ns - before_previous_->t_ns);
    const double h2 = toSeconds(sample.t_ns - previous_->t_ns);
    if (h1 > 0.0 && h2 > 0.0 && std::abs(h2 - h1) <= 0.2 * std::max(h1, h2)) {
      const double scale = std::sqrt(0.5 * (h1 + h2) / 6.0);
      for (double e : {sample.v_left - 2.0 * previous_->v_left + before_previous_->v_left,
                       sample.v_right - 2.0 * previous_->v_right + before_previous_->v_right}) {
        if (!std::isfinite(e)) continue;
        z_[static_cast<std::size_t>(next_)] = std::abs(e) * scale;
        next_ = (next_ + 1) % kWindow;
        count_ = std::min(count_ + 1, kWindow);
      }
    }
  }
  before_previous_ = previous_;
  previous_ = sample;
}

std::optional<double> WheelNoiseMeter::density() const {
  if (count_ < kMinCount) return std::nullopt;
  std::array<double, kWindow> z = z_;
  const auto mid = z.begin() + count_ / 2;
  std::nth_element(z.begin(), mid, z.begin() + count_);
  return *mid / 0.6745;
}

}  // namespace skidvio
