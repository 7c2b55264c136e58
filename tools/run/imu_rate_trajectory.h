#pragma once
/// trajectory_imu.tum, written by `skidvio run --imu-rate` (docs/outputs.md):
/// one pose T_G_O per accepted IMU sample, the filter's mean predicted there
/// between updates (Estimator::predictedPoseAtLatestImu), merged with the
/// keyframe poses (after their updates) into one TUM stream, in time order,
/// one pose per timestamp. A keyframe at the time of an IMU-rate pose
/// replaces it, so the file holds the updated pose at every keyframe.
///
/// Streams: only the poses of the last `hold_s` before the latest one are
/// held back (a keyframe at one of their times may still replace it, or one
/// between them be put in its place: with the camera time offset estimated,
/// a keyframe's time may lie before the frame that made it,
/// docs/camera_time_offset.md), so memory does not grow with the run.
#include <deque>
#include <filesystem>

#include "core/sensor_data.h"
#include "core/tum_file.h"
#include "filter/estimator_options.h"

namespace skidvio {

class ImuRateTrajectoryWriter {
 public:
  /// Creates (truncates) `file` and writes the TUM header comment. hold_s
  /// (>= 0): how far before the latest pose a keyframe may still come.
  explicit ImuRateTrajectoryWriter(const std::filesystem::path& file, double hold_s = 0.0);

  /// The predicted pose at an IMU sample. Ignored when its time is not after
  /// the latest pose given (a dropped sample repeats the previous time).
  void addImuPose(const StampedPose& T_G_O);
  /// The updated pose of a keyframe: replaces a held pose of the same time,
  /// or goes between the held poses; ignored (and counted) when older than
  /// every held pose.
  void addKeyframePose(const StampedPose& T_G_O);

  /// Writes the held pose, flushes and closes; std::runtime_error naming the
  /// file on failure.
  void close();

  /// Rows written so far (the held pose not counted until written).
  std::size_t rows() const { return tum_.rows(); }
  /// Keyframe poses that came after a later IMU-rate pose and were left out.
  long keyframesOutOfOrder() const { return keyframes_out_of_order_; }

 private:
  /// Writes the held poses older than hold_s before the latest one.
  void writeOld();

  TumWriter tum_;
  TimeNs hold_ns_ = 0;
  std::deque<StampedPose> held_;  ///< not yet written, in time order; the latest last
  long keyframes_out_of_order_ = 0;
};

/// The hold_s that run and the node give the writer: how far before the
/// latest IMU-rate pose a keyframe's pose may come. A keyframe is processed
/// once the sample after the first one at or after its key is in
/// (Estimator::processPending), one IMU spacing (at most 0.25 s: IMUs of
/// 4 Hz and faster) after the pose there; with t_d estimated its key may also
/// lie up to max_abs_s before its frame, and it waits rate_window_s / 2 more
/// for its capture Jacobian's rate window.
double imuRateHoldS(const CameraTimeOffsetOptions& t_d);

}  // namespace skidvio
