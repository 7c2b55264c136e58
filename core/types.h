#pragma once
/// Eigen aliases and fixed sizes shared by every module.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

namespace skidvio {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Vec5 = Eigen::Matrix<double, 5, 1>;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat2 = Eigen::Matrix2d;
using Mat3 = Eigen::Matrix3d;
using Mat5 = Eigen::Matrix<double, 5, 5>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Mat23 = Eigen::Matrix<double, 2, 3>;
using Mat32 = Eigen::Matrix<double, 3, 2>;
using Mat35 = Eigen::Matrix<double, 3, 5>;
using Mat65 = Eigen::Matrix<double, 6, 5>;
using Quat = Eigen::Quaterniond;
using VecX = Eigen::VectorXd;
using MatX = Eigen::MatrixXd;

/// Timestamps are integer nanoseconds end to end; seconds only at the output.
using TimeNs = std::int64_t;

constexpr double kNsPerSecond = 1e9;
inline double toSeconds(TimeNs t_ns) { return static_cast<double>(t_ns) / kNsPerSecond; }
inline TimeNs fromSeconds(double t_s) { return static_cast<TimeNs>(t_s * kNsPerSecond + (t_s >= 0 ? 0.5 : -0.5)); }

}  // namespace skidvio
