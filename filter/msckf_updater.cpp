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

  constexpr int kC = StateLayout::kCloneDim;
  // Column layout of the stacked H: every clone of the state, in time order.
  std::vector<StateBlock> blocks;
  std::map<TimeNs, int> column_of;
  int cols = 0;
  for (const auto& [t, clone] : state.clones()) {
    blocks.push_back(clone.block());
    column_of[t] = cols;
    cols += kC;
  }
  const double var = sigma_normalized_ * sigma_normalized_;
  // The clones' covariance, taken out of the state once per update.
  const MatX P_clones = state.covarianceOf(blocks);

  // Per gated feature: its projected compact rows N^T H_x (columns: its own
  // clones, 6 each) and where those clones sit in the stacked H.
  struct Projected {
    MatX H_o;
    VecX r_o;
    std::vector<int> columns;
  };
  std::vector<Projected> used;
  int total_rows = 0;
  std::vector<CloneObservation> obs;
  std::vector<Pose> fej;
  std::vector<int> columns;
  for (const FeatureTrack& track : tracks) {
    if (stats.used >= options_.max_features) break;
    // Observations whose clone is still in the window.
    obs.clear();
    fej.clear();
    columns.clear();
    for (std::size_t i = 0; i < track.clone_times.size(); ++i) {
      if (!state.hasClone(track.clone_times[i])) continue;
      const Clone& c = state.clone(track.clone_times[i]);
      obs.push_back({c.T_G_I, track.xy[i]});
      fej.push_back(c.T_G_I_fej);
      columns.push_back(column_of[track.clone_times[i]]);
    }
    const int n = static_cast<int>(obs.size());
    if (n < options_.min_observations) {
      ++stats.too_short;
      continue;
    }
    const TriangulationResult tri = triangulateFeature(obs, T_I_C_, options_.triangulation);
    if (!tri.ok()) {
      ++stats.triangulation_failed;
      continue;
    }
    FeatureJacobian fj;
    if (!computeFeatureJacobian(obs, T_I_C_, tri.p_G_f, &fj, options_.use_fej ? &fej : nullptr)) {
      ++stats.triangulation_failed;
      continue;
    }
    // Gate covariance before the projection, using that H_x is block diagonal
    // (one 2x6 block H_k per observation): M = H_x P_f H_x^T with P_f the
    // covariance of the feature's clones, about 10x fewer flops than the dense
    // H_o P_f H_o^T after the projection. Then S = N^T M N + sigma^2 I, with N^T
    // applied by the same rotations as to H_x (on the rows of M, then on the
    // rows of (N^T M)^T); docs/msckf_update.md "The updater".
    const int rows = 2 * n;
    MatX HP(rows, kC * n);  // H_x P_f
    for (int k = 0; k < n; ++k) {
      const auto H_k = fj.H_x.block<2, kC>(2 * k, kC * k);
      for (int l = 0; l < n; ++l) {
        HP.block<2, kC>(2 * k, kC * l).noalias() =
            H_k * P_clones.block<kC, kC>(columns[static_cast<std::size_t>(k)], columns[static_cast<std::size_t>(l)]);
      }
    }
    // Carried through the projection together: [H_x | M].
    MatX carried(rows, kC * n + rows);
    carried.leftCols(kC * n) = fj.H_x;
    for (int l = 0; l < n; ++l) {
      carried.middleCols(kC * n + 2 * l, 2) =
          HP.middleCols(kC * l, kC).lazyProduct(fj.H_x.block<2, kC>(2 * l, kC * l).transpose());
    }
    MatX H_f = fj.H_f;  // the projection overwrites it; the second pass needs the original
    nullspaceProjectInPlace(H_f, carried, fj.r);
    const int rows_o = rows - 3;
    MatX NtMt = carried.rightCols(rows).transpose();  // (N^T M)^T = M N  (M symmetric)
    VecX unused = VecX::Zero(rows);
    nullspaceProjectInPlace(fj.H_f, NtMt, unused);  // N^T M N
    MatX S = 0.5 * (NtMt + NtMt.transpose());
    S.diagonal().array() += var;
    if (!chiSquareTest(fj.r, S, chi2_, options_.chi2_multiplier).passed) {
      ++stats.gated_out;
      continue;
    }
    total_rows += rows_o;
    used.push_back({carried.leftCols(kC * n), std::move(fj.r), columns});
    ++stats.used;
  }
  stats.rows = total_rows;
  if (total_rows == 0) return stats;

  // [H r] in the updater's workspace: grown, never shrunk, so a steady run
  // does not allocate (and page-fault) a ~0.4 MB matrix every keyframe.
  if (stacked_.rows() < total_rows || stacked_.cols() < cols + 1) {
    stacked_.resize(std::max<Eigen::Index>(total_rows, stacked_.rows()), std::max<Eigen::Index>(cols + 1, stacked_.cols()));
  }
  Eigen::Ref<MatX> H_r = stacked_.topLeftCorner(total_rows, cols + 1);
  H_r.setZero();
  int row = 0;
  for (const Projected& f : used) {
    const int rows_o = static_cast<int>(f.H_o.rows());
    for (std::size_t k = 0; k < f.columns.size(); ++k)
      H_r.block(row, f.columns[k], rows_o, kC) = f.H_o.middleCols(static_cast<long>(k) * kC, kC);
    H_r.col(cols).segment(row, rows_o) = f.r_o;
    row += rows_o;
  }
  MatX H;
  VecX r;
  if (total_rows > cols) {
    compressStackedInPlace(H_r, &H, &r);
  } else {
    H = H_r.leftCols(cols);
    r = H_r.col(cols);
  }
  const MatX R = MatX::Identity(r.size(), r.size()) * var;
  stats.update_ok = state.update(H, blocks, r, R).ok();
  return stats;
}

}  // namespace skidvio
