#pragma once
/// One sample of any of the estimator's three input streams, as both the
/// offline run (tools/run/dataset_runner.h) and the ROS node (tools/ros/)
/// hand them to the SensorPipeline: IMU, wheels, or a camera frame whose
/// image is decoded only if the estimator wants it.
#include <opencv2/core.hpp>

#include <functional>
#include <optional>
#include <string>
#include <variant>

#include "core/sensor_data.h"

namespace skidvio {

/// The streams in the order samples with equal stamps are processed: IMU,
/// then wheels, then the camera, so a frame finds the motion data up to its
/// own time.
enum class SensorStream { kImu = 0, kWheels = 1, kCamera = 2 };
inline constexpr int kNumSensorStreams = 3;
const char* sensorStreamName(SensorStream stream);  ///< "imu0", "wheel0", "cam0"

/// A camera frame: pre-tracked features, or an image to decode on demand.
struct CameraSample {
  TimeNs t_ns = 0;
  /// The frame's features (cam0/tracks.csv); their t_ns is set from t_ns.
  std::optional<FeatureFrame> tracks;
  /// Otherwise the image: returns it as 8-bit grey (greyImage), throws
  /// InputError (or std::invalid_argument) when it cannot. Called at most
  /// once, and only for frames the estimator wants.
  std::function<cv::Mat()> load_grey;
  std::string source;  ///< names the image in errors: a file, or topic and stamp
};

using SensorSample = std::variant<ImuSample, WheelSample, CameraSample>;

inline SensorStream streamOf(const SensorSample& s) { return static_cast<SensorStream>(s.index()); }
inline TimeNs stampOf(const SensorSample& s) {
  return std::visit([](const auto& x) { return x.t_ns; }, s);
}
inline void setStamp(SensorSample& s, TimeNs t_ns) {
  std::visit([t_ns](auto& x) { x.t_ns = t_ns; }, s);
}

}  // namespace skidvio
