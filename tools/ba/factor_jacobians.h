#pragma once
/// Writing a factor's tangent Jacobians into Ceres's row-major ambient
/// blocks (tools/ba/pose_manifold.h: a pose's tangent Jacobian goes into the
/// first six of its seven columns, the seventh is zero).
#include <Eigen/Core>

namespace skidvio::ba {

/// jacobian: Ceres's rows x 7 row-major block (may be null: not requested).
template <int Rows, class Derived>
void setPoseJacobian(double* jacobian, const Eigen::MatrixBase<Derived>& d_r_d_tangent) {
  if (!jacobian) return;
  Eigen::Map<Eigen::Matrix<double, Rows, 7, Eigen::RowMajor>> J(jacobian);
  J.template leftCols<6>() = d_r_d_tangent;
  J.col(6).setZero();
}

/// A Euclidean block (ambient = tangent).
template <int Rows, int Cols, class Derived>
void setJacobian(double* jacobian, const Eigen::MatrixBase<Derived>& d_r_d_x) {
  if (!jacobian) return;
  if constexpr (Cols == 1) {
    Eigen::Map<Eigen::Matrix<double, Rows, 1>>{jacobian} = d_r_d_x;
  } else {
    Eigen::Map<Eigen::Matrix<double, Rows, Cols, Eigen::RowMajor>>{jacobian} = d_r_d_x;
  }
}

}  // namespace skidvio::ba
