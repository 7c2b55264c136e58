#pragma once
/// The files `skidvio run` writes per keyframe into its output folder
/// (docs/outputs.md): trajectory.tum (T_G_O), xi.csv (xi and sigma),
/// pose_cov.csv (covariance of T_G_O, for NEES), timing.csv (per stage). Streams: nothing is kept in memory but a compact
/// copy of the poses and covariances for the evaluation at the end.
#include <filesystem>
#include <optional>
#include <vector>

#include "core/csv_writer.h"
#include "core/pose_cov_file.h"
#include "core/tum_file.h"
#include "core/xi_file.h"
#include "filter/estimator.h"

namespace skidvio {

/// What the end-of-run evaluation needs of one keyframe.
struct KeyframeRecord {
  TimeNs t_ns = 0;
  Pose T_G_O;
  Mat6 P_O = Mat6::Zero();
  Xi xi = Xi::Zero();
  Xi xi_sigma = Xi::Zero();
  bool xi_degenerate = true;
  double total_ms = 0.0;
};

/// The record of one keyframe estimate.
KeyframeRecord keyframeRecord(const KeyframeEstimate& e);

class RunOutputs {
 public:
  /// Creates `dir` and the files.
  explicit RunOutputs(const std::filesystem::path& dir);
  void write(const KeyframeEstimate& e);
  /// Flushes and closes; std::runtime_error naming the file on failure.
  void close();
  const std::vector<KeyframeRecord>& records() const { return records_; }

 private:
  TumWriter trajectory_;
  XiWriter xi_;
  PoseCovWriter pose_cov_;
  CsvWriter timing_;
  std::vector<KeyframeRecord> records_;
};

}  // namespace skidvio
