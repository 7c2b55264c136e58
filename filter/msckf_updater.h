#pragma once
/// The MSCKF visual update of one keyframe (DESIGN.md section 8,
/// docs/msckf_update.md): for each selected feature track, triangulate,
/// build its residual and Jacobians (a ground point near the robot adds its
/// height row, ground_feature.h), chi-square gate, eliminate the feature
/// (left-nullspace projection, in normal-equation form:
/// feature_elimination.h); apply one EKF update of the survivors: from their stacked rows
/// (State::update) while these are fewer than the clone columns, else from
/// their summed normal equations (State::updateInformation).
#include <vector>

#include "core/matrix_buffer.h"
#include "filter/chi_square.h"
#include "filter/feature_database.h"
#include "filter/feature_elimination.h"
#include "filter/ground_feature.h"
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
  /// FEJ validity (docs/msckf_update.md): a track whose projections at the first
  /// estimates differ from those at the current estimates by more than this many
  /// pixel sigmas in some view gets its Jacobians at the current estimates.
  /// 0 = no check, the default: 1 fixes VIO alone on `short` but made
  /// `paper-loop` seed 1 worse (numbers in docs/msckf_update.md). Config key
  /// `filter.msckf.fej_max_discrepancy_sigma`.
  double fej_max_discrepancy_sigma = 0.0;
  /// Re-linearize clones (clone_relinearization.h) before the update: every
  /// clone whose correction since its first estimate, cloneCorrectionSize (m,
  /// rotation at a 1 m lever), exceeds this gets T_G_I_fej <- T_G_I with its
  /// covariance re-expressed so that the nullspace follows. 0 (the default):
  /// every clone at every update, current-estimate Jacobians with a consistent
  /// nullspace (FEJ2-style; 20 seeds of `short` without wheels: position NEES
  /// 9.2 -> 3.5, docs/msckf_update.md); < 0: never (plain FEJ). Config key
  /// `filter.msckf.fej_reset_correction_m`.
  double fej_reset_correction_m = 0.0;
  /// The update's form (docs/msckf_update.md "Two forms"): from the stacked
  /// projected rows (Kalman form) while they number at most this fraction of
  /// the clone columns, else from the normal equations; 0 = always the latter.
  /// Both give the same update; the fraction only sets the cost, and is the
  /// crossover measured with bench_estimator. Not a config key.
  double stacked_rows_fraction = 1.0;
  TriangulationOptions triangulation;
  /// Low-parallax tracks of a robot that turns in place or stands
  /// (triangulation ill-conditioned, too far for its baseline or beyond
  /// max_depth, and the IMU moved at most low_parallax_max_travel_m between
  /// the track's clones) are used at low_parallax_depth_m along their anchor
  /// bearing instead of dropped (m); 0 = dropped. The feature is eliminated
  /// all the same: with the clones hardly moving, its depth error lies in the
  /// span of H_f, and what the track adds is the rotation between its clones
  /// (docs/msckf_update.md "Low-parallax tracks"). Config keys
  /// `filter.msckf.low_parallax_depth_m`, `filter.msckf.low_parallax_max_travel_m`.
  double low_parallax_depth_m = 0.0;
  double low_parallax_max_travel_m = 0.1;
  /// Ground points near the robot get a height row (ground_feature.h); the
  /// estimator sets T_I_O. Config keys `filter.msckf.ground_features.*`.
  GroundFeatureOptions ground;
};

/// What one update did, for the per-keyframe report.
struct MsckfStats {
  int candidates = 0;             ///< tracks offered
  int too_short = 0;
  int triangulation_failed = 0;
  int gated_out = 0;
  int fej_resets = 0;             ///< clones re-linearized before this update
  int used = 0;                   ///< features in the update
  int ground_rows = 0;            ///< of them, features with a ground row (ground_feature.h)
  int ground_rejected = 0;        ///< ground rows the gate refused (the features then went without)
  int low_parallax = 0;           ///< of the used, features placed at low_parallax_depth_m
  int rows = 0;                   ///< projected rows of the used features (sum of 2n - 3, + 1 with a ground row)
  bool update_ok = true;          ///< false when the state rejected the update
  UpdateResult state_update;      ///< what State::update(Information) did (describe() for the event)
};

class MsckfUpdater {
 public:
  /// focal_px converts the pixel noise into normalized coordinates; T_I_O
  /// (odometer frame in I) places the ground under the clones (ground rows).
  MsckfUpdater(const MsckfOptions& options, const Pose& T_I_C, double focal_px, const Pose& T_I_O = Pose());

  /// Updates `state` with `tracks` (consumed: each track is used once).
  MsckfStats update(State& state, std::vector<FeatureTrack> tracks) const;
  /// The same with tracks owned by the caller (the estimator's
  /// FeatureDatabase); reorders `tracks`, longest first. Once the workspace
  /// has grown to the window, it does not allocate.
  MsckfStats update(State& state, std::vector<const FeatureTrack*>& tracks) const;

  /// Takes the per-track work storage for tracks of up to max_observations
  /// observations (and a ground row) in a window of max_clones clones, so
  /// that the first such track, however late in a run, does not allocate.
  void reserve(int max_observations, int max_clones);

  /// Re-linearizes the clones of `state` whose correction since their first
  /// estimate exceeds MsckfOptions::fej_reset_correction_m (all of them at 0,
  /// none when negative or without FEJ): State::resetCloneFirstEstimate with
  /// cloneRelinearizationJacobian. Returns how many.
  int relinearizeClones(State& state) const;

 private:
  /// The chi-square gate of one feature's projected measurement.
  bool gate(const FeatureJacobian& fj, const FeatureColumns& columns, const MatX& P_clones) const;

  MsckfOptions options_;
  Pose T_I_C_;
  Pose T_I_O_;
  double sigma_normalized_;
  ChiSquareTable chi2_;
  /// Work matrices of update(), not part of the updater's observable state
  /// (update() stays const): reused from keyframe to keyframe, so that a
  /// steady run does not allocate (and page-fault, once the allocator returned
  /// them) about 0.3 MB every keyframe. One updater must not be used from two
  /// threads at once.
  struct Workspace {
    MatX P_clones;  ///< covariance of all clones (and of the ground offset, last, when estimated)
    MatX Lambda;    ///< normal equations of the stacked projected measurement
    VecX g;
    MatrixBuffer H_o, r_o;  ///< the stacked projected rows while fewer than the clone columns
    MatrixBuffer R;         ///< their noise, sigma^2 I
    InformationUpdateScratch update;
    std::vector<StateBlock> blocks;     ///< the clones' blocks, in time order (then the ground offset's)
    std::vector<StateBlock> runs;       ///< the same columns as runs of adjacent blocks
    std::vector<TimeNs> column_times;   ///< their times: column 6 k is clone column_times[k]
    std::vector<TimeNs> relinearized;   ///< relinearizeClones
    // Of one track:
    std::vector<CloneObservation> obs;
    std::vector<Pose> fej;
    FeatureColumns columns;
    TriangulationScratch triangulation;
    MatrixBuffer C;  ///< residual covariance of the gate
    FeatureEliminationScratch elimination;
  };
  mutable Workspace work_;
};

}  // namespace skidvio
