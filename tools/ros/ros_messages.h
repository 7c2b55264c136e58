#pragma once
/// skidvio's estimates as ROS messages (docs/ros.md "Published topics").
/// The odom frame is the filter's G, the base frame its O; poses are T_G_O.
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/time.h>

#include <boost/array.hpp>

#include <string>

#include "filter/estimator.h"

namespace skidvio::ros_node {

struct Frames {
  std::string odom = "odom";       ///< G
  std::string base = "base_link";  ///< O
};

/// ros::Time of a stamp in ns (the sensors' header clock).
ros::Time rosTime(TimeNs t_ns);

/// ROS pose covariance (row-major 6x6 over x, y, z, then rotations about the
/// fixed axes of the parent frame) from skidvio's P_O over [dtheta_O; dp_G_O]
/// (right perturbation, R_G_O Exp(dtheta_O)): dtheta_G = R_G_O dtheta_O, so
/// P_ros = J P_O J^T with J = [0 I; R_G_O 0].
boost::array<double, 36> rosPoseCovariance(const Mat6& P_O, const Mat3& R_G_O);

/// The IMU-rate odometry: pose T_G_O with covariance, and the twist of O in O
/// (child frame): v_O = R_O_G (v_G_I + R_G_I (w_I x p_I_O)), w_O = R_O_I w_I,
/// w_I the latest gyro reading minus the bias estimate. Twist covariance:
/// R_O_G P_vv R_G_O for the velocity (lever arm left out), P_bg plus the
/// gyro's white noise over one sample, sigma_gyro^2 / dt, for the rate.
nav_msgs::Odometry odometryMessage(const ImuRatePrediction& p, const Vec3& w_m_I, const Pose& T_I_O,
                                   double gyro_noise_variance, const Frames& frames);

/// A keyframe's pose T_G_O with its covariance.
geometry_msgs::PoseWithCovarianceStamped keyframeMessage(const KeyframeEstimate& e, const Frames& frames);

/// The pose alone (the path's entries).
geometry_msgs::PoseStamped poseMessage(TimeNs t_ns, const Pose& T_G_O, const Frames& frames);

/// TF odom -> base.
geometry_msgs::TransformStamped transformMessage(TimeNs t_ns, const Pose& T_G_O, const Frames& frames);

}  // namespace skidvio::ros_node
