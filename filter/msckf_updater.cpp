#include "filter/msckf_updater.h"

#include <algorithm>

#include "filter/clone_relinearization.h"
#include "filter/fej_linearization_check.h"
#include "filter/feature_elimination.h"
#include "filter/msckf_feature_jacobian.h"

namespace skidvio {
namespace {

// The point depth_m along the bearing of `anchor` (normalized xy in its camera).
Vec3 farPointOnBearing(const CloneObservation& anchor, const Pose& T_I_C, double depth_m) {
  const Vec3 bearing_C = Vec3(anchor.xy.x(), anchor.xy.y(), 1.0).normalized();
  return (anchor.T_G_I * T_I_C) * (depth_m * bearing_C);
}

// The largest distance of a clone (IMU position) from the first of the track, m.
double largestTravel(const std::vector<CloneObservation>& obs) {
  double travel = 0.0;
  for (const CloneObservation& o : obs) travel = std::max(travel, (o.T_G_I.p - obs.front().T_G_I.p).norm());
  return travel;
}

}  // namespace

MsckfUpdater::MsckfUpdater(const MsckfOptions& options, const Pose& T_I_C, double focal_px, const Pose& T_I_O)
    : options_(options), T_I_C_(T_I_C), T_I_O_(T_I_O), sigma_normalized_(options.pixel_sigma / focal_px) {}

MsckfStats MsckfUpdater::update(State& state, std::vector<FeatureTrack> tracks) const {
  std::vector<const FeatureTrack*> pointers;
  for (const FeatureTrack& track : tracks) pointers.push_back(&track);
  return update(state, pointers);
}

MsckfStats MsckfUpdater::update(State& state, std::vector<const FeatureTrack*>& tracks) const {
  MsckfStats stats;
  stats.candidates = static_cast<int>(tracks.size());
  // Longest tracks carry the most information; ties by id keep runs reproducible.
  std::sort(tracks.begin(), tracks.end(), [](const FeatureTrack* a, const FeatureTrack* b) {
    return a->clone_times.size() != b->clone_times.size() ? a->clone_times.size() > b->clone_times.size()
                                                          : a->id < b->id;
  });

  constexpr int kC = StateLayout::kCloneDim;
  // Move the stale first estimates to the current ones, nullspace included,
  // before any Jacobian or covariance of this update is taken.
  stats.fej_resets = relinearizeClones(state);
  // Column layout of the stacked H: every clone of the state, in time order.
  std::vector<StateBlock>& blocks = work_.blocks;
  std::vector<TimeNs>& column_times = work_.column_times;
  blocks.clear();
  column_times.clear();
  for (const auto& [t, clone] : state.clones()) {
    blocks.push_back(clone.block());
    column_times.push_back(t);
  }
  const int clones = static_cast<int>(blocks.size());
  const int clone_cols = kC * clones;
  // The ground offset z_O_ground, when estimated, is one column after the
  // clones: only ground rows have an entry there (ground_feature.h).
  const bool offset_column = options_.ground.enabled && state.hasGroundOffset();
  if (offset_column) blocks.push_back(state.groundOffsetBlock());
  const int cols = clone_cols + (offset_column ? 1 : 0);
  const double z_O_ground = state.groundOffset();
  // The same columns as runs of adjacent clones (in the state the clones sit
  // one after another): the updates then multiply whole panels, not 6-wide strips.
  std::vector<StateBlock>& runs = work_.runs;
  runs.clear();
  for (const StateBlock& b : blocks) {
    if (!runs.empty() && runs.back().offset + runs.back().size == b.offset) {
      runs.back().size += b.size;
    } else {
      runs.push_back(b);
    }
  }
  const auto column_of = [&](TimeNs t) {
    return kC * static_cast<int>(std::lower_bound(column_times.begin(), column_times.end(), t) - column_times.begin());
  };
  const double var = sigma_normalized_ * sigma_normalized_;
  // The clones' covariance, taken out of the state once per update.
  MatX& P_clones = work_.P_clones;
  P_clones.resize(cols, cols);
  {
    const auto P = state.covariance();
    for (int i = 0; i < clones; ++i) {
      const int oi = blocks[static_cast<std::size_t>(i)].offset;
      for (int j = 0; j < clones; ++j) {
        P_clones.block<kC, kC>(kC * i, kC * j) = P.block<kC, kC>(oi, blocks[static_cast<std::size_t>(j)].offset);
      }
      if (offset_column) {
        P_clones.block<1, kC>(clone_cols, kC * i) = P.block<1, kC>(blocks.back().offset, oi);
        P_clones.block<kC, 1>(kC * i, clone_cols) = P.block<kC, 1>(oi, blocks.back().offset);
      }
    }
    if (offset_column) P_clones(clone_cols, clone_cols) = P(blocks.back().offset, blocks.back().offset);
  }

  // Two forms of one update (docs/msckf_update.md "Two forms"). While the
  // gated features' projected rows number at most stacked_rows_fraction x the
  // clone columns, the rows H_o, r_o are stacked and the update is the Kalman
  // one (cost linear in the rows). Past that, the normal equations Lambda = sum H_o^T
  // H_o (lower block triangle) and g = sum H_o^T r_o, accumulated feature by
  // feature without forming H_o (cost fixed by cols, "The updater").
  const int max_stacked_rows = static_cast<int>(options_.stacked_rows_fraction * cols);
  auto H_stack = work_.H_o.view(max_stacked_rows, cols);
  auto r_stack = work_.r_o.view<VecX>(max_stacked_rows);
  bool stacked = true;
  MatX& Lambda = work_.Lambda;
  VecX& g = work_.g;
  int total_rows = 0;
  std::vector<CloneObservation>& obs = work_.obs;
  std::vector<Pose>& fej = work_.fej;
  FeatureColumns& columns = work_.columns;
  columns.ground_offset = offset_column ? clone_cols : -1;
  for (const FeatureTrack* track_ptr : tracks) {
    const FeatureTrack& track = *track_ptr;
    if (stats.used >= options_.max_features) break;
    // Observations whose clone is still in the window.
    obs.clear();
    fej.clear();
    columns.clone.clear();
    for (std::size_t i = 0; i < track.clone_times.size(); ++i) {
      if (!state.hasClone(track.clone_times[i])) continue;
      const Clone& c = state.clone(track.clone_times[i]);
      obs.push_back({c.T_G_I, track.xy[i]});
      fej.push_back(c.T_G_I_fej);
      columns.clone.push_back(column_of(track.clone_times[i]));
    }
    const int n = static_cast<int>(obs.size());
    if (n < options_.min_observations) {
      ++stats.too_short;
      continue;
    }
    const TriangulationResult tri = triangulateFeature(obs, T_I_C_, options_.triangulation, 0, &work_.triangulation);
    // A track without parallax still tells the rotation between its clones.
    const bool low_parallax = !tri.ok() && options_.low_parallax_depth_m > 0.0 &&
                              (tri.status == TriangulationStatus::kIllConditioned ||
                               tri.status == TriangulationStatus::kInsufficientBaseline ||
                               tri.status == TriangulationStatus::kTooFar) &&
                              largestTravel(obs) <= options_.low_parallax_max_travel_m;
    if (!tri.ok() && !low_parallax) {
      ++stats.triangulation_failed;
      continue;
    }
    const Vec3 p_G_f =
        low_parallax ? farPointOnBearing(obs[static_cast<std::size_t>(tri.anchor_index)], T_I_C_, options_.low_parallax_depth_m)
                     : tri.p_G_f;
    FeatureJacobian fj;
    // FEJ only where the first estimates still describe the track's geometry.
    const bool fej_valid =
        options_.use_fej && (options_.fej_max_discrepancy_sigma <= 0.0 ||
                             fejProjectionDiscrepancy(obs, fej, T_I_C_, p_G_f, tri.anchor_index) <=
                                 options_.fej_max_discrepancy_sigma * sigma_normalized_);
    if (!computeFeatureJacobian(obs, T_I_C_, p_G_f, &fj, fej_valid ? &fej : nullptr)) {
      ++stats.triangulation_failed;
      continue;
    }
    // A ground point near the robot also gets its height row, linearized
    // where the bearings are, and is gated with it. A point the row does not
    // fit (not on the ground after all: a wall's foot, a stone) keeps its
    // bearings: it is gated again without the row.
    GroundRow ground;
    const bool ground_point = options_.ground.enabled && !low_parallax &&
                              groundRow(obs, fej_valid ? &fej : nullptr, T_I_O_, z_O_ground, p_G_f, options_.ground,
                                        sigma_normalized_, &ground);
    if (ground_point) appendGroundRow(ground, &fj);
    bool passed = gate(fj, columns, P_clones);
    if (!passed && ground_point) {
      removeGroundRow(&fj);
      ++stats.ground_rejected;
      passed = gate(fj, columns, P_clones);
    }
    if (!passed) {
      ++stats.gated_out;
      continue;
    }
    const int rows_o = static_cast<int>(fj.r.size()) - 3;
    if (stacked && total_rows + rows_o > max_stacked_rows) {
      // Too many rows for the Kalman form: what is stacked becomes normal equations.
      stacked = false;
      Lambda.setZero(cols, cols);
      g.setZero(cols);
      if (total_rows > 0) {  // (Eigen's blocking divides by the depth)
        Lambda.selfadjointView<Eigen::Lower>().rankUpdate(H_stack.topRows(total_rows).transpose());
        g.noalias() = H_stack.topRows(total_rows).transpose() * r_stack.head(total_rows);
      }
    }
    if (stacked) {
      projectedRowsInto(fj, columns, H_stack.middleRows(total_rows, rows_o), r_stack.segment(total_rows, rows_o),
                        &work_.elimination);
    } else {
      addEliminatedFeature(fj, columns, &Lambda, &g, &work_.elimination);
    }
    total_rows += rows_o;
    ++stats.used;
    if (fj.hasGroundRow()) ++stats.ground_rows;
    if (low_parallax) ++stats.low_parallax;
  }
  stats.rows = total_rows;
  if (total_rows == 0) return stats;

  if (stacked) {
    auto R = work_.R.view(total_rows, total_rows);
    R.setZero();
    R.diagonal().setConstant(var);
    stats.state_update = state.update(H_stack.topRows(total_rows), runs, r_stack.head(total_rows), R);
    stats.update_ok = stats.state_update.ok();
    return stats;
  }
  // The noise is sigma^2 I for every projected row, so the information is
  // Lambda / sigma^2 and g / sigma^2; one update of the clones from it equals
  // the update with the stacked (or QR-compressed) H_o and r_o.
  Lambda.triangularView<Eigen::StrictlyUpper>() = Lambda.transpose();
  Lambda /= var;
  g /= var;
  stats.state_update = state.updateInformation(Lambda, g, runs, &work_.update);
  stats.state_update.dof = total_rows;
  stats.update_ok = stats.state_update.ok();
  return stats;
}

void MsckfUpdater::reserve(int max_observations, int max_clones) {
  const Eigen::Index rows = 2 * max_observations + 1;
  work_.C.reserve(rows * rows);
  work_.elimination.Q1.reserve(rows * 3);
  work_.elimination.H_x.reserve(rows * StateLayout::kCloneDim * max_clones);
  work_.elimination.U.reserve(static_cast<std::size_t>(max_observations));
}

bool MsckfUpdater::gate(const FeatureJacobian& fj, const FeatureColumns& columns, const MatX& P_clones) const {
  // Gate on the projected measurement, computed from the unprojected one:
  // C = H_x P_f H_x^T + sigma^2 I is cheap while H_x is block diagonal, and
  // r_o^T (N^T C N)^-1 r_o is a 4-column least squares in the C^-1 metric.
  const int rows = static_cast<int>(fj.r.size());
  auto C = work_.C.view(rows, rows);
  featureResidualCovarianceInto(fj, P_clones, columns, sigma_normalized_ * sigma_normalized_, C);
  double d2 = 0.0;
  return projectedMahalanobisSquaredInPlace(C, fj.H_f, fj.r, &d2) &&
         d2 <= options_.chi2_multiplier * chi2_.threshold(rows - 3);
}

int MsckfUpdater::relinearizeClones(State& state) const {
  if (!options_.use_fej || options_.fej_reset_correction_m < 0.0) return 0;
  std::vector<TimeNs>& reset = work_.relinearized;
  reset.clear();
  for (const auto& [t, clone] : state.clones()) {
    if (options_.fej_reset_correction_m == 0.0 ||
        cloneCorrectionSize(clone.T_G_I_fej, clone.T_G_I) > options_.fej_reset_correction_m) {
      reset.push_back(t);
    }
  }
  for (const TimeNs t : reset) {
    const Clone& c = state.clone(t);
    state.resetCloneFirstEstimate(t, cloneRelinearizationJacobian(c.T_G_I_fej, c.T_G_I));
  }
  return static_cast<int>(reset.size());
}

}  // namespace skidvio
