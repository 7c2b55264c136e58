#pragma once
/// A reprojection factor whose host and target are the camera's capture
/// poses, at stamp + t_d on the IMU clock, for the camera-IMU time offset t_d
/// (beyond camera.time_offset_s) as one variable of the window (docs/ba.md
/// "Camera time offset"; the filter's model, filter/camera_time_offset.h).
/// A keyframe's pose is at its frame's stamp; to first order the capture pose is
///   R(t_d) = R Exp(w_I t_d),   p(t_d) = p + v_G_I t_d,
/// with J = [w_I; v_G_I] (captureTimeJacobian) fixed when the keyframe's
/// observations arrive, as OpenVINS fixes it at cloning. The error of the
/// first order is half the acceleration times t_d^2 (0.6 mm at 40 ms and 0.8
/// m/s^2). Parameters: the inner factor's (pose_h, pose_j, landmark), then t_d (1).
#include <ceres/cost_function.h>

#include <memory>

#include "core/types.h"

namespace skidvio::ba {

class CaptureTimeReprojection : public ceres::CostFunction {
 public:
  /// inner: ReprojectionFactor or BearingReprojectionFactor (2 residuals,
  /// blocks pose_h, pose_j, landmark). J_host, J_target: [w_I; v_G_I] of each keyframe.
  CaptureTimeReprojection(std::unique_ptr<ceres::CostFunction> inner, const Vec6& J_host, const Vec6& J_target);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;
  const ceres::CostFunction& inner() const { return *inner_; }

 private:
  std::unique_ptr<ceres::CostFunction> inner_;
  Vec6 J_host_, J_target_;
};

}  // namespace skidvio::ba
