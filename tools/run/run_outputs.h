#pragma once
/// The files `skidvio run` writes per keyframe into its output folder
/// (docs/outputs.md): trajectory.tum (T_G_O), xi.csv (xi and sigma),
/// pose_cov.csv (covariance of T_G_O, for NEES), timing.csv (per stage),
/// imu_state.csv (velocity, IMU biases and the camera time offset, to
/// diagnose a run), and
/// with imu_rate trajectory_imu.tum (T_G_O per IMU sample and keyframe,
/// imu_rate_trajectory.h). Streams: nothing is kept in memory but a compact
/// copy of the keyframe poses and covariances for the evaluation at the end.
#include <filesystem>
#include <optional>
#include <vector>

#include "core/csv_writer.h"
#include "core/pose_cov_file.h"
#include "core/tum_file.h"
#include "core/xi_file.h"
#include "filter/estimator.h"
#include "tools/run/imu_rate_trajectory.h"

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
  double camera_time_offset_s = 0.0, camera_time_offset_sigma_s = 0.0;  ///< 0, 0: not estimated
};

/// The record of one keyframe estimate.
KeyframeRecord keyframeRecord(const KeyframeEstimate& e);

class RunOutputs {
 public:
  /// Creates `dir` and the files (trajectory_imu.tum only with imu_rate;
  /// imu_rate_hold_s as ImuRateTrajectoryWriter's hold_s).
  explicit RunOutputs(const std::filesystem::path& dir, bool imu_rate = false, double imu_rate_hold_s = 0.0);
  void write(const KeyframeEstimate& e);
  /// The pose predicted at an IMU sample (Estimator::predictedPoseAtLatestImu)
  /// into trajectory_imu.tum; ignored without imu_rate.
  void writeImuPose(const StampedPose& T_G_O);
  bool imuRate() const { return imu_rate_.has_value(); }
  /// Flushes and closes; std::runtime_error naming the file on failure.
  void close();
  const std::vector<KeyframeRecord>& records() const { return records_; }

 private:
  TumWriter trajectory_;
  XiWriter xi_;
  PoseCovWriter pose_cov_;
  CsvWriter timing_;
  CsvWriter imu_state_;
  std::optional<ImuRateTrajectoryWriter> imu_rate_;
  std::vector<KeyframeRecord> records_;
};

}  // namespace skidvio
