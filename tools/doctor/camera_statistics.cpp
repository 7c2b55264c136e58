#include "tools/doctor/camera_statistics.h"

#include <algorithm>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "tools/doctor/sample_statistics.h"

namespace skidvio {
namespace {

template <typename Field>
double medianField(const std::vector<ImageStatistics>& images, Field field) {
  std::vector<double> values;
  for (const ImageStatistics& s : images) values.push_back(static_cast<double>(s.*field));
  return medianOf(values);
}

}  // namespace

ImageStatisticsAccumulator::ImageStatisticsAccumulator(const FrontendOptions& options, cv::Mat usable)
    : options_(options), usable_(std::move(usable)) {}

ImageStatistics ImageStatisticsAccumulator::add(const cv::Mat& grey) {
  if (grey.type() != CV_8UC1) throw std::invalid_argument("ImageStatisticsAccumulator: image is not 8-bit grey");
  if (!detector_) {
    width_ = grey.cols;
    height_ = grey.rows;
    detector_.emplace(options_, width_, height_);
  } else if (grey.cols != width_ || grey.rows != height_) {
    throw std::invalid_argument("ImageStatisticsAccumulator: image size changed");
  }
  ImageStatistics s;
  const double pixels = static_cast<double>(grey.total());
  s.mean_brightness = cv::mean(grey)[0];
  s.saturated_share = cv::countNonZero(grey >= 250) / pixels;
  s.black_share = cv::countNonZero(grey <= 5) / pixels;
  cv::Mat laplacian;
  cv::Laplacian(grey, laplacian, CV_64F);
  cv::Scalar mean, stddev;
  cv::meanStdDev(laplacian, mean, stddev);
  s.laplacian_variance = stddev[0] * stddev[0];
  s.features = static_cast<int>(detector_->detect(grey, {}, usable_).size());
  images_.push_back(s);
  return s;
}

ImageStreamStatistics ImageStatisticsAccumulator::result() const {
  ImageStreamStatistics r;
  r.images = images_.size();
  if (images_.empty()) return r;
  r.width = width_;
  r.height = height_;
  r.mean_brightness = medianField(images_, &ImageStatistics::mean_brightness);
  r.saturated_share = medianField(images_, &ImageStatistics::saturated_share);
  r.black_share = medianField(images_, &ImageStatistics::black_share);
  r.laplacian_variance = medianField(images_, &ImageStatistics::laplacian_variance);
  r.features = medianField(images_, &ImageStatistics::features);
  r.min_features = std::min_element(images_.begin(), images_.end(), [](const auto& a, const auto& b) {
                     return a.features < b.features;
                   })->features;
  return r;
}

void TrackStatisticsAccumulator::add(const FeatureFrame& frame) {
  per_frame_.push_back(static_cast<double>(frame.features.size()));
  for (const FeatureObservation& o : frame.features) ++length_[o.feature_id];
}

TrackStreamStatistics TrackStatisticsAccumulator::result() const {
  TrackStreamStatistics r;
  r.frames = per_frame_.size();
  if (per_frame_.empty()) return r;
  r.features_per_frame = medianOf(per_frame_);
  r.min_features = static_cast<std::size_t>(*std::min_element(per_frame_.begin(), per_frame_.end()));
  r.tracks = length_.size();
  std::vector<double> lengths;
  for (const auto& entry : length_) lengths.push_back(static_cast<double>(entry.second));
  r.track_length = medianOf(lengths);
  r.track_length_p90 = quantileOf(lengths, 0.9);
  return r;
}

}  // namespace skidvio
