#include "tools/ba/capture_time_reprojection.h"

#include "core/so3.h"
#include "tools/ba/ba_parameters.h"
#include "tools/ba/factor_jacobians.h"

namespace skidvio::ba {
namespace {

using PoseJacobian = Eigen::Matrix<double, 2, kPoseParamSize, Eigen::RowMajor>;

// The pose block moved to the capture time: (q Exp(w t_d), p + v t_d), on
// the quaternion (no rotation matrix); dq = Exp(w t_d) is returned for the Jacobians.
Quat capturePose(const double* pose, const Vec6& J, double t_d, double* out) {
  const Quat dq = ExpQuat(Vec3(J.head<3>() * t_d));
  Eigen::Map<Quat>(out + kPoseQuatOffset) = Eigen::Map<const Quat>(pose + kPoseQuatOffset) * dq;
  Eigen::Map<Vec3>(out + kPosePositionOffset) = Eigen::Map<const Vec3>(pose + kPosePositionOffset) + J.tail<3>() * t_d;
  return dq;
}

}  // namespace

CaptureTimeReprojection::CaptureTimeReprojection(std::unique_ptr<ceres::CostFunction> inner, const Vec6& J_host,
                                                 const Vec6& J_target)
    : inner_(std::move(inner)), J_host_(J_host), J_target_(J_target) {
  set_num_residuals(2);
  *mutable_parameter_block_sizes() = inner_->parameter_block_sizes();
  mutable_parameter_block_sizes()->push_back(1);
}

bool CaptureTimeReprojection::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const double t_d = parameters[3][0];
  double host[kPoseParamSize], target[kPoseParamSize];
  const Quat dq_host = capturePose(parameters[0], J_host_, t_d, host);
  const Quat dq_target = capturePose(parameters[1], J_target_, t_d, target);
  // The inner factor reads three blocks (a fourth entry keeps GCC's
  // speculative devirtualization from warning about a read past three).
  const double* inner_parameters[4] = {host, target, parameters[2], parameters[3]};
  if (!jacobians) return inner_->Evaluate(inner_parameters, residuals, nullptr);
  // The poses' Jacobians are needed for t_d's even when not asked for.
  PoseJacobian d_host, d_target;
  double* inner_jacobians[4] = {d_host.data(), d_target.data(), jacobians[2], nullptr};
  if (!inner_->Evaluate(inner_parameters, residuals, inner_jacobians)) return false;
  // R Exp(dtheta) Exp(w t_d) = R Exp(w t_d) Exp(Exp(w t_d)^T dtheta): the
  // rotation columns turn by Exp(w t_d)^T; position columns are unchanged.
  auto toKeyPose = [](const PoseJacobian& d_capture, const Quat& dq, double* out) {
    Eigen::Matrix<double, 2, 6> d = d_capture.leftCols<6>();
    d.leftCols<3>() = d.leftCols<3>() * dq.toRotationMatrix().transpose();
    setPoseJacobian<2>(out, d);
  };
  if (jacobians[0]) toKeyPose(d_host, dq_host, jacobians[0]);
  if (jacobians[1]) toKeyPose(d_target, dq_target, jacobians[1]);
  // d/dt_d of the capture pose's tangent is J (w is parallel to w t_d).
  if (jacobians[3])
    setJacobian<2, 1>(jacobians[3], Vec2(d_host.leftCols<6>() * J_host_ + d_target.leftCols<6>() * J_target_));
  return true;
}

}  // namespace skidvio::ba
