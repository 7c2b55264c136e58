#include "frontend/klt_tracker.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace skidvio {

namespace {

/// Throws before the members are built from unusable options.
const FrontendOptions& checked(const FrontendOptions& options) {
  const std::string problem = frontendOptionsProblem(options);
  if (!problem.empty()) throw std::invalid_argument(problem);
  return options;
}

}  // namespace

KltTracker::KltTracker(const FrontendOptions& options)
    : options_(checked(options)),
      lucas_kanade_(options.klt_window_px, options.klt_max_iterations, options.klt_epsilon) {
  const std::size_t n = static_cast<std::size_t>(options_.num_features);  // the usual point count
  ok_.reserve(n);
  alive_.reserve(n);
  forward_.reserve(n);
  back_.reserve(n);
}

void KltTracker::buildPyramid(const cv::Mat& grey, ImagePyramid& pyramid) const {
  if (grey.type() != CV_8UC1) throw std::invalid_argument("KltTracker::buildPyramid: image must be CV_8UC1");
  pyramid.build(grey, options_.klt_pyramid_levels, options_.klt_window_px);
}

bool KltTracker::inUsableRegion(const cv::Point2f& p, const cv::Size& size, const cv::Mat& usable) const {
  const double b = options_.border_px;
  if (!(p.x >= b && p.y >= b && p.x <= size.width - 1 - b && p.y <= size.height - 1 - b)) return false;  // NaN too
  if (usable.empty()) return true;
  const int u = std::clamp(cvRound(p.x), 0, usable.cols - 1), v = std::clamp(cvRound(p.y), 0, usable.rows - 1);
  return usable.at<unsigned char>(v, u) != 0;
}

void KltTracker::track(const ImagePyramid& prev, const ImagePyramid& next, const std::vector<cv::Point2f>& prev_uv,
                       std::vector<cv::Point2f>& next_uv, std::vector<KltStatus>& status,
                       const cv::Mat& usable, const std::vector<cv::Point2f>* predicted_uv) {
  const std::size_t n = prev_uv.size();
  next_uv.assign(n, cv::Point2f(0.0f, 0.0f));
  status.assign(n, KltStatus::kLostFlow);
  if (n == 0) return;
  if (prev.empty() || next.empty()) throw std::invalid_argument("KltTracker::track: empty pyramid");
  const cv::Size image_size = prev.image(0).size();
  if (next.image(0).size() != image_size) throw std::invalid_argument("KltTracker::track: images differ in size");
  if (!usable.empty() && (usable.type() != CV_8UC1 || usable.size() != image_size))
    throw std::invalid_argument("KltTracker::track: usable mask must be CV_8UC1 of the image size");

  if (predicted_uv && predicted_uv->size() != n)
    throw std::invalid_argument("KltTracker::track: predicted_uv must have one point per prev_uv");

  if (predicted_uv) next_uv = *predicted_uv;
  lucas_kanade_.track(prev, next, prev_uv, next_uv, options_.klt_pyramid_levels, predicted_uv != nullptr, ok_);

  // Backward flow only for the points that survived the forward checks.
  alive_.clear();
  forward_.clear();
  for (std::size_t i = 0; i < n; ++i) {
    if (!ok_[i]) continue;  // stays kLostFlow
    if (!inUsableRegion(next_uv[i], image_size, usable)) {
      status[i] = KltStatus::kLostBorder;
      continue;
    }
    alive_.push_back(i);
    forward_.push_back(next_uv[i]);
  }
  if (alive_.empty()) return;

  // The backward flow starts at the original position (as VINS-Mono does):
  // a true track converges there at once, so one pyramid level above the
  // image is enough; a wrong one drifts away or fails. This halves the cost
  // of the check.
  back_.clear();
  for (std::size_t i : alive_) back_.push_back(prev_uv[i]);
  lucas_kanade_.track(next, prev, forward_, back_, std::min(options_.klt_pyramid_levels, 1), /*start_at_to_uv=*/true,
                      ok_);
  const double fb2 = options_.fb_threshold_px * options_.fb_threshold_px;
  for (std::size_t k = 0; k < alive_.size(); ++k) {
    const std::size_t i = alive_[k];
    const double dx = back_[k].x - prev_uv[i].x, dy = back_[k].y - prev_uv[i].y;
    status[i] = (ok_[k] && dx * dx + dy * dy <= fb2) ? KltStatus::kTracked : KltStatus::kLostForwardBackward;
  }
}

}  // namespace skidvio
