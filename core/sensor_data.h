#pragma once
/// Sensor samples as they come from a dataset (DESIGN.md sections 2 and 10).
/// Every timestamp is int64 nanoseconds.
#include <string>
#include <vector>

#include "core/pose.h"
#include "core/types.h"

namespace skidvio {

/// One IMU reading in frame I: w_m = w_I + b_g + n_g, a_m = R_G_I^T (a_G - g) + b_a + n_a.
struct ImuSample {
  TimeNs t_ns = 0;
  Vec3 w_m = Vec3::Zero();  ///< rad/s
  Vec3 a_m = Vec3::Zero();  ///< m/s^2
};

/// Left and right track speeds, nominal wheel radius applied (m/s).
struct WheelSample {
  TimeNs t_ns = 0;
  double v_left = 0.0;
  double v_right = 0.0;
};

/// One image of cam0/data.csv; filename relative to cam0/data/.
struct ImageEntry {
  TimeNs t_ns = 0;
  std::string filename;
};

/// One distorted pixel observation of a tracked feature (cam0/tracks.csv).
struct FeatureObservation {
  std::int64_t feature_id = 0;
  Vec2 uv = Vec2::Zero();  ///< px, distorted
};

/// All feature observations of one camera frame.
struct FeatureFrame {
  TimeNs t_ns = 0;
  std::vector<FeatureObservation> features;
};

/// A timestamped pose; in ground truth and TUM files this is T_G_O.
struct StampedPose {
  TimeNs t_ns = 0;
  Pose T;
};

/// A position-only truth sample in G (gps0/data.csv).
struct GpsSample {
  TimeNs t_ns = 0;
  Vec3 p_G = Vec3::Zero();  ///< m
};

}  // namespace skidvio
