#pragma once
/// What the camera stream offers the frontend (docs/doctor.md "Camera"): per
/// image its brightness, exposure (saturated and black pixels), sharpness
/// (variance of the Laplacian) and the corners the frontend's own detector
/// finds; for pre-tracked features (cam0/tracks.csv) the features per frame
/// and the length of the tracks.
#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

#include <opencv2/core.hpp>

#include "core/sensor_data.h"
#include "frontend/frontend_options.h"
#include "frontend/grid_detector.h"

namespace skidvio {

/// One image's numbers.
struct ImageStatistics {
  double mean_brightness = 0.0;   ///< grey level, 0..255
  double saturated_share = 0.0;   ///< share of pixels >= 250
  double black_share = 0.0;       ///< share of pixels <= 5
  double laplacian_variance = 0.0;  ///< sharpness: low for a blurred or featureless image
  int features = 0;               ///< corners of the frontend's detector (at most num_features)
};

/// Medians over the images measured.
struct ImageStreamStatistics {
  std::size_t images = 0;
  double mean_brightness = 0.0;
  double saturated_share = 0.0;
  double black_share = 0.0;
  double laplacian_variance = 0.0;
  double features = 0.0;
  int min_features = 0;
  int width = 0, height = 0;
};

/// Measures images one at a time with the frontend's detector (grid_detector.h).
class ImageStatisticsAccumulator {
 public:
  /// `usable` is the frontend's mask (empty: every pixel).
  explicit ImageStatisticsAccumulator(const FrontendOptions& options, cv::Mat usable = cv::Mat());

  /// `grey` is CV_8UC1, every image the same size (std::invalid_argument otherwise).
  ImageStatistics add(const cv::Mat& grey);
  ImageStreamStatistics result() const;

 private:
  FrontendOptions options_;
  cv::Mat usable_;
  std::vector<ImageStatistics> images_;
  int width_ = 0, height_ = 0;
  std::optional<GridDetector> detector_;  ///< made at the first image (needs its size)
};

struct TrackStreamStatistics {
  std::size_t frames = 0;
  double features_per_frame = 0.0;   ///< median
  std::size_t min_features = 0;
  std::size_t tracks = 0;            ///< distinct feature ids
  double track_length = 0.0;         ///< median frames per track
  double track_length_p90 = 0.0;
};

/// Counts features per frame and frames per feature id of cam0/tracks.csv.
class TrackStatisticsAccumulator {
 public:
  void add(const FeatureFrame& frame);
  TrackStreamStatistics result() const;

 private:
  std::vector<double> per_frame_;
  std::unordered_map<std::int64_t, std::size_t> length_;
};

}  // namespace skidvio
