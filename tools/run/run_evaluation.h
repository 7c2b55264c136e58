#pragma once
/// The accuracy of a run against the dataset's ground truth (when it has
/// any): ATE, final drift, NEES, xi against truth/xi.csv.
#include <optional>
#include <string>
#include <vector>

#include "tools/eval/trajectory_metrics.h"
#include "tools/run/run_outputs.h"

namespace skidvio {

struct XiAccuracy {
  Vec5 rmse = Vec5::Zero();              ///< per component, against the truth at each keyframe
  Vec5 inside_3sigma = Vec5::Zero();     ///< fraction of keyframes with |error| <= 3 sigma
  Vec5 final_error = Vec5::Zero();
  int count = 0;
};

struct RunAccuracy {
  int keyframes_matched = 0;
  double path_length_m = 0.0;  ///< of the ground truth at the matched keyframes
  AbsoluteTrajectoryError ate_posyaw;
  AbsoluteTrajectoryError ate_se3;
  Vec3 final_drift = Vec3::Zero();
  double nees_position = 0.0;     ///< average over keyframes
  double nees_orientation = 0.0;
  std::optional<XiAccuracy> xi;
};

/// Evaluates the records against the dataset's groundtruth/ (and truth/xi.csv
/// if present); nullopt when the dataset has no ground truth.
std::optional<RunAccuracy> evaluateRun(const std::vector<KeyframeRecord>& records, const std::string& dataset_dir);

}  // namespace skidvio
