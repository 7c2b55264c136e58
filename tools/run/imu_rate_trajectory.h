#pragma once
/// trajectory_imu.tum, written by `skidvio run --imu-rate` (docs/outputs.md):
/// one pose T_G_O per accepted IMU sample, the filter's mean predicted there
/// between updates (Estimator::predictedPoseAtLatestImu), merged with the
/// keyframe poses (after their updates) into one TUM stream, in time order,
/// one pose per timestamp. A keyframe at the time of an IMU-rate pose
/// replaces it, so the file holds the updated pose at every keyframe.
///
/// Streams: only the latest pose is held back (a keyframe at the same time
/// may still replace it), so memory does not grow with the run.
#include <filesystem>
#include <optional>

#include "core/sensor_data.h"
#include "core/tum_file.h"

namespace skidvio {

class ImuRateTrajectoryWriter {
 public:
  /// Creates (truncates) `file` and writes the TUM header comment.
  explicit ImuRateTrajectoryWriter(const std::filesystem::path& file);

  /// The predicted pose at an IMU sample. Ignored when its time is not after
  /// the latest pose given (a dropped sample repeats the previous time).
  void addImuPose(const StampedPose& T_G_O);
  /// The updated pose of a keyframe: replaces a held IMU-rate pose of the
  /// same time; ignored (and counted) when older than the latest pose given.
  void addKeyframePose(const StampedPose& T_G_O);

  /// Writes the held pose, flushes and closes; std::runtime_error naming the
  /// file on failure.
  void close();

  /// Rows written so far (the held pose not counted until written).
  std::size_t rows() const { return tum_.rows(); }
  /// Keyframe poses that came after a later IMU-rate pose and were left out.
  long keyframesOutOfOrder() const { return keyframes_out_of_order_; }

 private:
  void hold(const StampedPose& pose);

  TumWriter tum_;
  std::optional<StampedPose> held_;  ///< the latest pose, not yet written
  long keyframes_out_of_order_ = 0;
};

}  // namespace skidvio
