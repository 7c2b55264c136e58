#pragma once
/// Where features should appear after a known camera rotation: the initial
/// flow of rotation-aided KLT (docs/frontend.md "Rotation-aided tracking").
///
/// A feature's ray is rotated and re-projected as if its point were at
/// infinite depth: uv1 = project(R_C1_C0 * bearing(uv0)). The translation
/// between the frames is ignored, so near points are off by their parallax;
/// KLT's pyramid search takes up that remainder.
#include <opencv2/core.hpp>

#include <vector>

#include "core/camera_model.h"
#include "core/types.h"

namespace skidvio {

/// Predicted distorted pixels (px) in frame C1 of the distorted pixels `uv_C0`
/// of frame C0, for the rotation R_C1_C0 (rotates C0 vectors into C1; from
/// the gyro: R_C1_C0 = (R_I_C^T R_I0_I1 R_I_C)^T, see GyroRotationIntegrator).
/// A pixel whose ray cannot be unprojected or whose rotated ray does not
/// project (behind the camera, outside the lens model's valid region) keeps
/// its C0 position, i.e. no prediction.
std::vector<cv::Point2f> predictRotatedPixels(const CameraModel& camera, const Mat3& R_C1_C0,
                                              const std::vector<cv::Point2f>& uv_C0);
/// The same into `uv_C1` (resized to uv_C0's size; its storage is reused).
void predictRotatedPixels(const CameraModel& camera, const Mat3& R_C1_C0, const std::vector<cv::Point2f>& uv_C0,
                          std::vector<cv::Point2f>& uv_C1);

}  // namespace skidvio
