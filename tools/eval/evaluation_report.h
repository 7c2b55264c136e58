#pragma once
/// Everything `skidvio eval` measures about one estimate, gathered in one
/// struct (docs/evaluation.md): ATE, final drift and RPE against ground
/// truth, RMSE against GPS, xi error against the true xi, NEES from the pose
/// covariances. Each part is present only when its inputs are.
#include <optional>
#include <string>
#include <vector>

#include "core/pose_cov_file.h"
#include "core/xi_file.h"
#include "tools/eval/gps_error.h"
#include "tools/eval/relative_pose_error.h"
#include "tools/eval/roll_pitch_error.h"
#include "tools/eval/trajectory_metrics.h"
#include "tools/eval/trajectory_nees.h"
#include "tools/eval/xi_error.h"

namespace skidvio {

struct EvaluationOptions {
  Alignment alignment = Alignment::kPosYaw;  ///< for ATE and GPS RMSE
  double max_diff_s = 0.01;                  ///< association tolerance, s (evo's default)
  std::vector<double> segment_lengths_m = defaultRpeSegmentLengths();
  double xi_settle_s = kDefaultXiSettleSeconds;  ///< xi envelope test after this time, s (xiError)
};

/// "se3", "posyaw", "none".
const char* alignmentName(Alignment alignment);
/// Parses alignmentName's names; std::invalid_argument listing them otherwise.
Alignment parseAlignment(const std::string& name);

/// The whole ground truth's size, when EvaluationInputs::groundtruth holds
/// only the poses around the estimate's stamps (samples_around.h).
struct GroundtruthExtent {
  int poses = 0;
  double length_m = 0.0;  ///< path length of all its positions
};

/// The data to evaluate, already read. Empty vectors are absent inputs; the
/// names are the files they came from (for the report and messages).
struct EvaluationInputs {
  std::vector<StampedPose> estimate;  ///< T_G_O per keyframe (required)
  std::vector<StampedPose> groundtruth;
  /// Set when `groundtruth` is a streamed subset (`skidvio run` does so);
  /// unset, the count and length are those of `groundtruth`.
  std::optional<GroundtruthExtent> groundtruth_extent;
  std::vector<GpsSample> gps;
  std::vector<StampedXi> xi_estimate;
  std::vector<StampedXi> xi_truth;
  std::vector<StampedPoseCovariance> pose_covariance;
  std::string estimate_name, groundtruth_name, gps_name, xi_estimate_name, xi_truth_name, pose_covariance_name;
};

/// The ground-truth part: ATE, drift and RPE on the associated poses.
struct TrajectoryEvaluation {
  int associated = 0;               ///< estimate poses paired with a truth pose
  int groundtruth_poses = 0;
  double groundtruth_length_m = 0;  ///< path length of the associated truth positions
  AbsoluteTrajectoryError ate;
  Vec3 final_drift = Vec3::Zero();  ///< finalDrift(): no alignment
  RelativePoseError rpe;
  RollPitchError roll_pitch;       ///< no alignment needed (invariant to yaw)
};

struct EvaluationReport {
  EvaluationOptions options;
  std::string estimate_name, groundtruth_name, gps_name, xi_estimate_name, xi_truth_name, pose_covariance_name;

  int estimate_poses = 0;
  double estimate_duration_s = 0.0;
  double estimate_length_m = 0.0;
  /// End minus start position of the estimate: the final drift of a run that
  /// ends where it started (the paper's Table "final drift"), usable without truth.
  Vec3 estimate_end_minus_start = Vec3::Zero();

  std::optional<TrajectoryEvaluation> trajectory;  ///< with ground truth
  std::optional<GpsError> gps;                      ///< with GPS
  std::optional<XiError> xi;                        ///< with an xi estimate and truth
  std::optional<TrajectoryNees> nees;               ///< with covariances and ground truth
  std::vector<std::string> notes;                   ///< what was skipped and why
};

/// Computes every metric whose inputs are present. Throws InputError (naming
/// the estimate file) when the estimate is empty, when ground truth is given
/// but fewer than 2 estimate poses associate with it, or when GPS is given
/// but no GPS stamp falls inside the estimate: these are time-base mistakes.
EvaluationReport evaluate(const EvaluationInputs& inputs, const EvaluationOptions& options = {});

}  // namespace skidvio
