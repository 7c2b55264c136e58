#include "filter/msckf_updater.h"

#include <algorithm>
#include <map>

#include "filter/measurement_compression.h"
#include "filter/msckf_feature_jacobian.h"
#include "filter/nullspace_projection.h"

namespace skidvio {

MsckfUpdater::MsckfUpdater(const MsckfOptions& options, const Pose& T_I_C, double focal_px)
    : options_(options), T_I_C_(T_I_C), sigma_normalized_(options.pixel_sigma / focal_px) {}

MsckfStats MsckfUpdater::update(State& state, std::vector<FeatureTrack> tracks) const {
  MsckfStats stats;
  stats.candidates = static_cast<int>(tracks.size());
  // Longest tracks carry the most information; ties by id keep runs reproducible.
  std::sort(tracks.begin(), tracks.end(), [](const FeatureTrack& a, const FeatureTrack& b) {
    return a.clone_times.size() != b.clone_times.size() ? a.clone_times.size() > b.clone_times.size() : a.id < b.id;
  });

  // Column layout of the stacked H: every clone of the state, in time order.
  std::vector<StateBlock> blocks;
  std::map<TimeNs, int> column_of;
  int cols = 0;
  for (const auto& [t, clone] : state.clones()) {
    blocks.push_back(clone.block());
    column_of[t] = cols;
    cols += StateLayout::kCloneDim;
  }
  const double var = sigma_normalized_ * sigma_normalized_;
  const MatX P_clones = state.covarianceOf(blocks);

  std::vector<MatX> H_rows;
  std::vector<VecX> r_rows;
  int total_rows = 0;
  for (const FeatureTrack& track : tracks) {
    if (stats.used >= options_.max_features) break;
    // Observations whose clone is still in the window.
    std::vector<CloneObservation> obs;
    std::vector<Pose> fej;
    std::vector<TimeNs> times;
    for (std::size_t i = 0; i < track.clone_times.size(); ++i) {
      if (!state.hasClone(track.clone_times[i])) continue;
      const Clone& c = state.clone(track.clone_times[i]);
      obs.push_back({c.T_G_I, track.xy[i]});
      fej.push_back(c.T_G_I_fej);
      times.push_back(track.clone_times[i]);
    }
    if (static_cast<int>(obs.size()) < options_.min_observations) {
      ++stats.too_short;
      continue;
    }
    const TriangulationResult tri = triangulateFeature(obs, T_I_C_, options_.triangulation);
    if (!tri.ok()) {
      ++stats.triangulation_failed;
      continue;
    }
    FeatureJacobian fj;
    if (!computeFeatureJacobian(obs, T_I_C_, tri.p_G_f, &fj, &fej)) {
      ++stats.triangulation_failed;
      continue;
    }
    nullspaceProjectInPlace(fj.H_f, fj.H_x, fj.r);
    MatX H = MatX::Zero(fj.H_x.rows(), cols);
    for (std::size_t k = 0; k < times.size(); ++k)
      H.middleCols(column_of[times[k]], StateLayout::kCloneDim) =
          fj.H_x.middleCols(static_cast<long>(k) * StateLayout::kCloneDim, StateLayout::kCloneDim);
    // Gate: S = H P_clones H^T + sigma^2 I, with the clones' covariance taken
    // out of the state once per update (two GEMMs a feature instead of one
    // per pair of clone blocks).
    MatX S = H * P_clones * H.transpose();
    S.diagonal().array() += var;
    if (!chiSquareTest(fj.r, S, chi2_, options_.chi2_multiplier).passed) {
      ++stats.gated_out;
      continue;
    }
    total_rows += static_cast<int>(H.rows());
    H_rows.push_back(std::move(H));
    r_rows.push_back(std::move(fj.r));
    ++stats.used;
  }
  stats.rows = total_rows;
  if (total_rows == 0) return stats;

  MatX H(total_rows, cols);
  VecX r(total_rows);
  int row = 0;
  for (std::size_t i = 0; i < H_rows.size(); ++i) {
    H.middleRows(row, H_rows[i].rows()) = H_rows[i];
    r.segment(row, r_rows[i].size()) = r_rows[i];
    row += static_cast<int>(H_rows[i].rows());
  }
  compressMeasurementInPlace(H, r);
  const MatX R = MatX::Identity(r.size(), r.size()) * var;
  stats.update_ok = state.update(H, blocks, r, R).ok();
  return stats;
}

}  // namespace skidvio
