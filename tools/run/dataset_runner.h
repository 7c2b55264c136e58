#pragma once
/// Runs the estimator over a dataset folder (`skidvio run`, issue 8): merges
/// IMU, wheels and camera in time order (TimeOrderedQueue) into the
/// SensorPipeline, which the ROS node shares, and hands every keyframe
/// estimate to a sink. The camera input is cam0/tracks.csv when present
/// (simulator) or the images of cam0/data.csv through the frontend; an image
/// is decoded only when the estimator wants the frame.
#include <functional>
#include <string>

#include "core/dataset.h"
#include "filter/estimator.h"
#include "tools/run/latency_histogram.h"
#include "tools/run/run_config.h"
#include "tools/run/time_ordered_queue.h"

namespace skidvio {

enum class CameraSource {
  kAuto,    ///< tracks.csv if present, else images, else none
  kTracks,  ///< cam0/tracks.csv (InputError if absent)
  kImages,  ///< cam0/data.csv through the frontend (InputError if absent)
  kNone,    ///< wheel-inertial only
};

struct RunProgress {
  TimeNs data_t_ns = 0;        ///< time of the latest sample fed
  double data_elapsed_s = 0.0; ///< data time since the first sample
  double wall_s = 0.0;         ///< wall time since the start of the run
  long keyframes = 0;
};

struct RunSummary {
  CameraSource camera_used = CameraSource::kNone;
  /// The filter used ground rows (filter.msckf.ground_features): then the
  /// camera's height over the odometer frame's ground plane, from T_I_O and
  /// T_I_C (m), which the rows take as exact (docs/msckf_update.md "Limits").
  bool ground_rows = false;
  double camera_over_ground_m = 0.0;
  /// With filter.msckf.ground_features.estimate_offset: the ground's height
  /// in the odometer frame at the end of the run and its sigma, m (sigma 0:
  /// not estimated).
  double ground_offset_m = 0.0, ground_offset_sigma_m = 0.0;
  /// RunCallbacks::should_stop ended the run early: the outputs cover the
  /// data up to data_duration_s only.
  bool interrupted = false;
  double data_duration_s = 0.0;
  double wall_s = 0.0;
  double cpu_s = 0.0;            ///< CPU time of the run's thread (thread_cpu_clock.h)
  double estimator_cpu_s = 0.0;  ///< sum of the keyframe stage timings (s)
  LatencyHistogram decode_ms;    ///< per decoded image: reading and decoding (thread CPU, ms)
  LatencyHistogram tracking_ms;  ///< per decoded image: the frontend's track() (thread CPU, ms)
  long unreadable_images = 0;        ///< images that could not be loaded: each cost its frame
  std::string first_unreadable_image;  ///< the first one's error, empty if none
  EstimatorCounters counters;
  std::vector<HealthEvent> events;
  ReadStats imu_stats, wheel_stats, camera_stats;
};

struct RunCallbacks {
  std::function<void(const KeyframeEstimate&)> on_keyframe;
  /// When set: after every IMU sample (and the keyframes it completed, which
  /// go to on_keyframe first) the pose T_G_O predicted at it
  /// (Estimator::predictedPoseAtLatestImu). Unset, nothing is predicted.
  std::function<void(const StampedPose&)> on_imu_pose;
  /// Called about every progress_interval_s of wall time.
  std::function<void(const RunProgress&)> on_progress;
  double progress_interval_s = 1.0;
  /// Asked between samples; true ends the run cleanly there (SIGINT/SIGTERM).
  std::function<bool()> should_stop;
};

/// The merge queue options of a config: the wheel and camera time offsets
/// (the window is unused offline: the streams are sorted files).
TimeOrderedQueueOptions queueOptionsFor(const RunConfig& config);

/// The camera input a run of `config` over `dataset` uses: `source`, or with
/// kAuto the dataset's tracks, else its images, else none; none whenever
/// `filter.use_camera` is off.
CameraSource resolveCameraSource(const Dataset& dataset, CameraSource source, const RunConfig& config);

/// Runs `config` over the dataset at `dataset_dir`. Throws InputError for an
/// unusable dataset or config (naming file and line); faults inside the data
/// are handled by the estimator and reported in the summary.
RunSummary runDataset(const std::string& dataset_dir, const RunConfig& config, CameraSource source,
                      const RunCallbacks& callbacks);

}  // namespace skidvio
