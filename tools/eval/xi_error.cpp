#include "tools/eval/xi_error.h"

#include <algorithm>
#include <cmath>

namespace skidvio {
namespace {

/// Truth at t_ns, or nothing when too far outside its span.
std::optional<Xi> truthAt(const std::vector<StampedXi>& truth, TimeNs t_ns, double max_diff_s) {
  if (truth.empty()) return std::nullopt;
  if (truth.size() == 1) return truth.front().xi;
  const TimeNs tol = fromSeconds(max_diff_s);
  if (t_ns <= truth.front().t_ns) {
    if (truth.front().t_ns - t_ns > tol) return std::nullopt;
    return truth.front().xi;
  }
  if (t_ns >= truth.back().t_ns) {
    if (t_ns - truth.back().t_ns > tol) return std::nullopt;
    return truth.back().xi;
  }
  const auto after = std::upper_bound(truth.begin(), truth.end(), t_ns,
                                      [](TimeNs t, const StampedXi& x) { return t < x.t_ns; });
  const StampedXi& b = *after;
  const StampedXi& a = *(after - 1);
  const double s = static_cast<double>(t_ns - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  return Xi(a.xi + s * (b.xi - a.xi));
}

/// Start time (s after t0) of the final run of true entries, or empty when the last is false.
std::optional<double> insideSince(const std::vector<TimeNs>& t_ns, const std::vector<bool>& inside) {
  if (inside.empty() || !inside.back()) return std::nullopt;
  std::size_t k = inside.size();
  while (k > 0 && inside[k - 1]) --k;
  return toSeconds(t_ns[k] - t_ns.front());
}

}  // namespace

XiError xiError(const std::vector<StampedXi>& estimate, const std::vector<StampedXi>& truth, double max_diff_s,
                double settle_s) {
  XiError out;
  out.settle_s = settle_s;
  std::vector<TimeNs> t;
  std::vector<Xi> err;
  std::vector<std::optional<Vec5>> sigma;
  for (const StampedXi& e : estimate) {
    const std::optional<Xi> x = truthAt(truth, e.t_ns, max_diff_s);
    if (!x) {
      ++out.skipped;
      continue;
    }
    t.push_back(e.t_ns);
    err.push_back(e.xi - *x);
    sigma.push_back(e.sigma);
  }
  out.count = static_cast<int>(t.size());
  if (out.count == 0) return out;
  const TimeNs settled_from = t.front() + fromSeconds(settle_s);

  std::vector<TimeNs> t_sigma;
  std::vector<bool> all_inside;
  for (int k = 0; k < XiIndex::kDim; ++k) {
    XiComponentError& c = out.components[static_cast<std::size_t>(k)];
    std::vector<double> abs_err;
    std::vector<TimeNs> t_k;
    std::vector<bool> inside;
    double sum = 0.0, sum_nes = 0.0;
    int nes_count = 0, inside_after_settle = 0;
    for (std::size_t i = 0; i < t.size(); ++i) {
      const double e = err[i](k);
      abs_err.push_back(std::abs(e));
      sum += e;
      if (!sigma[i]) continue;
      const double s = (*sigma[i])(k);
      t_k.push_back(t[i]);
      inside.push_back(std::abs(e) <= 3.0 * s);
      if (t[i] >= settled_from) {
        ++c.with_sigma_after_settle;
        if (inside.back()) ++inside_after_settle;
      }
      if (s > 0.0) {
        sum_nes += e * e / (s * s);
        ++nes_count;
      }
    }
    c.abs_error = errorStatistics(abs_err);
    c.mean_error = sum / out.count;
    c.final_error = err.back()(k);
    c.with_sigma = static_cast<int>(inside.size());
    if (c.with_sigma > 0) {
      c.fraction_inside_3sigma =
          static_cast<double>(std::count(inside.begin(), inside.end(), true)) / c.with_sigma;
    }
    if (c.with_sigma_after_settle > 0) {
      c.fraction_inside_3sigma_after_settle = static_cast<double>(inside_after_settle) / c.with_sigma_after_settle;
    }
    c.inside_since_s = insideSince(t_k, inside);
    if (nes_count > 0) c.mean_normalized_error_sq = sum_nes / nes_count;
    if (k == 0) {
      t_sigma = t_k;
      all_inside = inside;
    } else {
      for (std::size_t i = 0; i < inside.size(); ++i) all_inside[i] = all_inside[i] && inside[i];
    }
  }
  if (!all_inside.empty()) {
    out.fraction_all_inside_3sigma =
        static_cast<double>(std::count(all_inside.begin(), all_inside.end(), true)) / all_inside.size();
  }
  out.all_inside_since_s = insideSince(t_sigma, all_inside);
  return out;
}

}  // namespace skidvio
