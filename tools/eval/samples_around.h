#pragma once
/// The few samples of a long, time-sorted stream (ground truth or xi truth at
/// IMU rate) that an evaluation at a short list of stamps (the keyframes)
/// looks at: for each stamp the last sample at or before it and the first
/// after it, plus the stream's first and last sample. Nearest-sample
/// association (associateByTime), interpolation (interpolatePose) and the xi
/// truth lookup (xiError) only ever read these, so they give the same result
/// on the kept samples as on the whole stream, which is read once and never
/// held (issue 21: memory flat in the run length).
#include <cstddef>
#include <optional>
#include <utility>
#include <vector>

#include "core/types.h"

namespace skidvio {

template <typename Sample>
class SamplesAround {
 public:
  /// stamps: sorted by time (duplicates allowed).
  explicit SamplesAround(std::vector<TimeNs> stamps) : stamps_(std::move(stamps)) {}

  /// The next sample of the stream, in strictly increasing time.
  void add(const Sample& s) {
    if (!last_) keep(s);  // the first sample
    // s is the first sample after every stamp before it that is still waiting.
    for (; next_ < stamps_.size() && stamps_[next_] < s.t_ns; ++next_) {
      if (last_) keep(*last_);
      keep(s);
    }
    last_ = s;
    ++count_;
  }

  /// Samples added so far.
  std::size_t count() const { return count_; }

  /// The kept samples in time order, the stream's last one included.
  std::vector<Sample> take() {
    if (last_) keep(*last_);
    return std::move(kept_);
  }

 private:
  void keep(const Sample& s) {
    if (kept_.empty() || kept_.back().t_ns < s.t_ns) kept_.push_back(s);
  }

  std::vector<TimeNs> stamps_;
  std::size_t next_ = 0;  ///< the first stamp whose following sample has not come yet
  std::optional<Sample> last_;
  std::size_t count_ = 0;
  std::vector<Sample> kept_;
};

}  // namespace skidvio
