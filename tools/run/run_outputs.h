#pragma once
/// The files `skidvio run` writes per keyframe into its output folder
/// (docs/outputs.md): trajectory.tum (T_G_O), xi.csv (xi and sigma),
/// pose_cov.csv (covariance of T_G_O, for NEES), timing.csv (per stage),
/// imu_state.csv (velocity, IMU biases and the camera time offset, to
/// diagnose a run), and
/// with imu_rate trajectory_imu.tum (T_G_O per IMU sample and keyframe,
/// imu_rate_trajectory.h). Streams: nothing of a keyframe is kept in memory
/// but the last camera time offset (for the report); the end-of-run
/// evaluation reads the files back (run_evaluation.h).
#include <cstddef>
#include <filesystem>
#include <optional>

#include "core/csv_writer.h"
#include "core/pose_cov_file.h"
#include "core/tum_file.h"
#include "core/xi_file.h"
#include "filter/estimator.h"
#include "tools/run/imu_rate_trajectory.h"

namespace skidvio {

/// The header of timing.csv; total [ms] is its column kTimingTotalMsColumn.
inline constexpr const char* kTimingHeader =
    "#timestamp [ns],propagation [ms],odometry [ms],msckf [ms],total [ms],clones,features_used,odometry_outcome,"
    "xi_degenerate";
inline constexpr std::size_t kTimingColumns = 9;
inline constexpr std::size_t kTimingTotalMsColumn = 4;

/// The camera-IMU time offset t_d of a keyframe beyond camera.time_offset_s (0, 0: not estimated).
struct CameraTimeOffsetEstimate {
  double t_d_s = 0.0, sigma_s = 0.0;
};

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
  std::size_t keyframes() const { return trajectory_.rows(); }
  /// Of the last keyframe written.
  const CameraTimeOffsetEstimate& lastCameraTimeOffset() const { return last_camera_time_offset_; }

 private:
  TumWriter trajectory_;
  XiWriter xi_;
  PoseCovWriter pose_cov_;
  CsvWriter timing_;
  CsvWriter imu_state_;
  std::optional<ImuRateTrajectoryWriter> imu_rate_;
  CameraTimeOffsetEstimate last_camera_time_offset_;
};

}  // namespace skidvio
