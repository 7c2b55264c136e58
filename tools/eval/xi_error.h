#pragma once
/// Error of the estimated kinematic parameters xi against the truth
/// (docs/evaluation.md "xi error"; the paper's convergence figure): per
/// component, the error at each estimate keyframe, whether the truth lies
/// inside the estimate's +-3 sigma envelope, and from when on it stays there.
#include <array>
#include <optional>
#include <vector>

#include "core/xi_file.h"
#include "tools/eval/trajectory_metrics.h"

namespace skidvio {

struct XiComponentError {
  ErrorStatistics abs_error;     ///< |xi_est - xi_true| over the keyframes (m or unitless)
  double mean_error = 0.0;       ///< mean of xi_est - xi_true (bias)
  double final_error = 0.0;      ///< xi_est - xi_true at the last keyframe
  int with_sigma = 0;            ///< keyframes that carry a sigma
  double fraction_inside_3sigma = 0.0;  ///< of with_sigma: |e| <= 3 sigma
  /// Seconds from the first compared keyframe to the start of the final run
  /// of keyframes that are all inside (0: inside throughout); empty when the
  /// last keyframe is outside or there are no sigmas.
  std::optional<double> inside_since_s;
  /// mean of e^2 / sigma^2 over keyframes with sigma > 0 (1 for a consistent filter).
  double mean_normalized_error_sq = 0.0;
};

struct XiError {
  int count = 0;    ///< estimate keyframes compared
  int skipped = 0;  ///< estimate keyframes outside the truth's span
  std::array<XiComponentError, XiIndex::kDim> components;
  double fraction_all_inside_3sigma = 0.0;  ///< keyframes with every component inside
  std::optional<double> all_inside_since_s; ///< as inside_since_s, for all components together
};

/// Compares each estimate keyframe with the truth linearly interpolated at
/// its stamp; keyframes more than max_diff_s outside the truth's span are
/// skipped (within max_diff_s the nearest end is used). A truth of one row is
/// a constant xi. Both inputs sorted by time.
XiError xiError(const std::vector<StampedXi>& estimate, const std::vector<StampedXi>& truth, double max_diff_s = 0.01);

}  // namespace skidvio
