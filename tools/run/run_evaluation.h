#pragma once
/// The accuracy of a run against the dataset's ground truth, computed by the
/// same code as `skidvio eval` (tools/eval/evaluation_report.h) from the
/// run's keyframe estimates (read back from its files), plus the
/// SE(3)-aligned ATE beside the pos-yaw one, and a few headline numbers for
/// reports and tests.
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "tools/eval/evaluation_report.h"

namespace skidvio {

struct XiAccuracy {
  Vec5 rmse = Vec5::Zero();           ///< per component, against the interpolated truth
  Vec5 inside_3sigma = Vec5::Zero();  ///< fraction of keyframes with |error| <= 3 sigma
  /// The same over the keyframes at least settle_s after the first (NaN: none).
  Vec5 inside_3sigma_after_settle = Vec5::Constant(std::numeric_limits<double>::quiet_NaN());
  double settle_s = 0.0;
  Vec5 final_error = Vec5::Zero();
  int count = 0;
};

struct RunAccuracy {
  EvaluationReport report;     ///< everything, pos-yaw alignment (as `skidvio eval`)
  int keyframes_matched = 0;
  double path_length_m = 0.0;  ///< of the ground truth at the matched keyframes
  AbsoluteTrajectoryError ate_posyaw;
  AbsoluteTrajectoryError ate_se3;
  Vec3 final_drift = Vec3::Zero();
  double nees_position = 0.0;  ///< average over keyframes
  double nees_orientation = 0.0;
  std::optional<XiAccuracy> xi;
};

/// A run's keyframe estimates, as its folder holds them (docs/outputs.md).
struct RunEstimate {
  std::vector<StampedPose> poses;                      ///< trajectory.tum: T_G_O
  std::vector<StampedXi> xi;                           ///< xi.csv, with sigma
  std::vector<StampedPoseCovariance> pose_covariance;  ///< pose_cov.csv
};

/// Reads trajectory.tum, xi.csv and pose_cov.csv of a finished run with at
/// least one keyframe (InputError naming the file otherwise).
RunEstimate readRunEstimate(const std::filesystem::path& run_dir);

/// Evaluates the estimate against the dataset's groundtruth/, gps0/ and
/// truth/xi.csv (those present); nullopt when the dataset has no ground truth
/// or the estimate no pose. The two truths are streamed once, keeping only
/// their samples around the keyframe stamps (samples_around.h), so memory
/// follows the keyframes, not the length of the truth at IMU rate.
std::optional<RunAccuracy> evaluateRun(RunEstimate estimate, const std::string& dataset_dir);

}  // namespace skidvio
