#pragma once
/// Simulated pre-tracked features (cam0/tracks.csv): the landmarks a camera
/// at T_G_C sees (in front, 1-40 m away, projected inside the image with the
/// camera model; no occlusion), followed like a KLT tracker would: a landmark
/// seen in consecutive frames keeps its feature id until its track breaks
/// (with some probability per frame, or when it leaves the view); new tracks
/// fill up to max_features. Pixels get Gaussian noise and a fraction of them
/// gross errors (outliers).
#include <cstdint>
#include <random>
#include <unordered_map>
#include <vector>

#include "core/camera_model.h"
#include "core/pose.h"
#include "core/sensor_data.h"
#include "tools/sim/landmark_world.h"

namespace skidvio::sim {

struct CameraSimOptions {
  int max_features = 150;                ///< tracked features per frame
  double track_break_probability = 0.04;  ///< per frame and track
  double outlier_fraction = 0.02;        ///< share of observations with a gross error
  double outlier_min_px = 5.0;
  double outlier_max_px = 40.0;
  double border_px = 2.0;                ///< features closer to the image edge are not seen
  double min_depth_m = 1.0;              ///< visibility range along the optical axis, m
  double max_depth_m = 40.0;
};

/// What the simulator knows about one observation.
struct ObservationTruth {
  std::int64_t feature_id = 0;
  int landmark = -1;            ///< index into LandmarkWorld::landmarks()
  Vec2 uv_true = Vec2::Zero();  ///< noiseless distorted pixel
  bool outlier = false;
};

class FeatureTrackSimulator {
 public:
  /// pixel_sigma_px: per-axis noise; noise false: exact pixels, no outliers.
  FeatureTrackSimulator(const CameraSimOptions& options, const CameraModel& camera, const LandmarkWorld& world,
                        bool noise, double pixel_sigma_px, std::uint64_t seed);

  /// Observations of the frame at t_ns taken from T_G_C (sorted by feature id);
  /// truth, when given, gets one entry per observation in the same order.
  FeatureFrame observe(TimeNs t_ns, const Pose& T_G_C, std::vector<ObservationTruth>* truth);

  std::int64_t tracksStarted() const { return next_id_; }

 private:
  CameraSimOptions o_;
  const CameraModel& camera_;
  const LandmarkWorld& world_;
  bool noise_;
  double sigma_;
  std::mt19937_64 rng_;
  std::unordered_map<int, std::int64_t> active_;  ///< landmark -> feature id, tracked in the last frame
  std::int64_t next_id_ = 0;
};

}  // namespace skidvio::sim
