#pragma once
/// Error of the estimated kinematic parameters xi against the truth
/// (docs/evaluation.md "xi error"; the paper's convergence figure): per
/// component, the error at each estimate keyframe, whether the truth lies
/// inside the estimate's +-3 sigma envelope (over the whole run and after a
/// settling time), and from when on it stays there.
#include <array>
#include <optional>
#include <vector>

#include "core/xi_file.h"
#include "tools/eval/trajectory_metrics.h"

namespace skidvio {

/// The settling time of the issue #5 convergence criterion, s.
constexpr double kDefaultXiSettleSeconds = 30.0;

struct XiComponentError {
  ErrorStatistics abs_error;     ///< |xi_est - xi_true| over the keyframes (m or unitless)
  double mean_error = 0.0;       ///< mean of xi_est - xi_true (bias)
  double final_error = 0.0;      ///< xi_est - xi_true at the last keyframe
  int with_sigma = 0;            ///< keyframes that carry a sigma
  double fraction_inside_3sigma = 0.0;  ///< of with_sigma: |e| <= 3 sigma
  /// Keyframes with a sigma at least XiError::settle_s after the first compared keyframe.
  int with_sigma_after_settle = 0;
  /// Of with_sigma_after_settle: |e| <= 3 sigma (issue #5: "inside its 3-sigma
  /// envelope within 30 s ... and for at least 90 % of the run after that");
  /// empty when no keyframe with a sigma is after the settling time.
  std::optional<double> fraction_inside_3sigma_after_settle;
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
  double settle_s = 0.0;  ///< the settling time of fraction_inside_3sigma_after_settle, s
  std::array<XiComponentError, XiIndex::kDim> components;
  double fraction_all_inside_3sigma = 0.0;  ///< keyframes with every component inside
  std::optional<double> all_inside_since_s; ///< as inside_since_s, for all components together
};

/// Compares each estimate keyframe with the truth linearly interpolated at
/// its stamp; keyframes more than max_diff_s outside the truth's span are
/// skipped (within max_diff_s the nearest end is used). A truth of one row is
/// a constant xi. Both inputs sorted by time. The settled fractions count the
/// keyframes whose stamp is at least settle_s (s) after the first compared one.
XiError xiError(const std::vector<StampedXi>& estimate, const std::vector<StampedXi>& truth, double max_diff_s = 0.01,
                double settle_s = kDefaultXiSettleSeconds);

}  // namespace skidvio
