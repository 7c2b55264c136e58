#pragma once
/// The samples of a time-sorted stream inside a time window, the one
/// definition the estimator's windows and the doctor's still periods share.
#include <algorithm>
#include <vector>

#include "core/types.h"

namespace skidvio {

/// The samples with t0_ns <= t_ns <= t1_ns of `samples` (sorted by t_ns),
/// into `out` (its storage kept: no allocation once it is large enough).
template <typename Sample>
void samplesBetween(const std::vector<Sample>& samples, TimeNs t0_ns, TimeNs t1_ns, std::vector<Sample>& out) {
  const auto first = std::lower_bound(samples.begin(), samples.end(), t0_ns,
                                      [](const Sample& s, TimeNs t) { return s.t_ns < t; });
  const auto last = std::upper_bound(first, samples.end(), t1_ns, [](TimeNs t, const Sample& s) { return t < s.t_ns; });
  out.assign(first, last);
}

/// The same, as a new vector.
template <typename Sample>
std::vector<Sample> samplesBetween(const std::vector<Sample>& samples, TimeNs t0_ns, TimeNs t1_ns) {
  std::vector<Sample> out;
  samplesBetween(samples, t0_ns, t1_ns, out);
  return out;
}

}  // namespace skidvio
