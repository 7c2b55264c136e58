#pragma once
/// The MSCKF visual update of one keyframe (DESIGN.md section 8,
/// docs/msckf_update.md): for each selected feature track, triangulate,
/// build its residual and Jacobians, project onto the left nullspace of the
/// feature Jacobian, chi-square gate; stack the survivors, compress by QR
/// and apply one EKF update.
#include <vector>

#include "filter/chi_square.h"
#include "filter/feature_database.h"
#include "filter/state.h"
#include "filter/triangulation.h"

namespace skidvio {

struct MsckfOptions {
  double pixel_sigma = 1.0;       ///< px, isotropic measurement noise
  int max_features = 40;          ///< per update; the longest tracks first
  int min_observations = 3;       ///< shorter tracks are dropped
  double chi2_multiplier = 1.0;   ///< scales the 95% threshold
  /// Evaluate H_x and H_f at the clones' first estimates (FEJ) when true, at
  /// their current estimates when false; the residual always uses the current
  /// ones. The estimator sets it from PropagatorParams::use_fej (config key
  /// `filter.use_fej`), as for the propagation and the odometry update.
  bool use_fej = true;
  TriangulationOptions triangulation;
};

/// What one update did, for the per-keyframe report.
struct MsckfStats {
  int candidates = 0;             ///< tracks offered
  int too_short = 0;
  int triangulation_failed = 0;
  int gated_out = 0;
  int used = 0;                   ///< features in the update
  int rows = 0;                   ///< stacked rows before compression
  bool update_ok = true;          ///< false when the state rejected the update
};

class MsckfUpdater {
 public:
  /// focal_px converts the pixel noise into normalized coordinates.
  MsckfUpdater(const MsckfOptions& options, const Pose& T_I_C, double focal_px);

  /// Updates `state` with `tracks` (consumed: each track is used once).
  MsckfStats update(State& state, std::vector<FeatureTrack> tracks) const;

 private:
  MsckfOptions options_;
  Pose T_I_C_;
  double sigma_normalized_;
  ChiSquareTable chi2_;
  /// Workspace for the stacked [H r] of update(): not part of the updater's
  /// observable state (update() stays const), kept to avoid a large allocation
  /// per keyframe. One updater must not be used from two threads at once.
  mutable MatX stacked_;
};

}  // namespace skidvio
