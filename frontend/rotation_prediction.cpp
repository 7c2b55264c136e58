#include "frontend/rotation_prediction.h"

#include <cmath>
#include <optional>

namespace skidvio {

std::vector<cv::Point2f> predictRotatedPixels(const CameraModel& camera, const Mat3& R_C1_C0,
                                              const std::vector<cv::Point2f>& uv_C0) {
  std::vector<cv::Point2f> uv_C1;
  predictRotatedPixels(camera, R_C1_C0, uv_C0, uv_C1);
  return uv_C1;
}

void predictRotatedPixels(const CameraModel& camera, const Mat3& R_C1_C0, const std::vector<cv::Point2f>& uv_C0,
                          std::vector<cv::Point2f>& uv_C1) {
  uv_C1 = uv_C0;
  for (cv::Point2f& uv : uv_C1) {
    const std::optional<Vec3> bearing_C0 = camera.unprojectBearing(Vec2(uv.x, uv.y));
    if (!bearing_C0) continue;
    const std::optional<Vec2> predicted = camera.project(R_C1_C0 * *bearing_C0);
    if (!predicted || !std::isfinite(predicted->x()) || !std::isfinite(predicted->y())) continue;
    uv = cv::Point2f(static_cast<float>(predicted->x()), static_cast<float>(predicted->y()));
  }
}

}  // namespace skidvio
