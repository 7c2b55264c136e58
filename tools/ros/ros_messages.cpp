#include "tools/ros/ros_messages.h"

namespace skidvio::ros_node {
namespace {

geometry_msgs::Pose rosPose(const Pose& T) {
  geometry_msgs::Pose m;
  m.position.x = T.p.x();
  m.position.y = T.p.y();
  m.position.z = T.p.z();
  const Quat q = T.quat();
  m.orientation.x = q.x();
  m.orientation.y = q.y();
  m.orientation.z = q.z();
  m.orientation.w = q.w();
  return m;
}

void setVector(geometry_msgs::Vector3& m, const Vec3& v) {
  m.x = v.x();
  m.y = v.y();
  m.z = v.z();
}

boost::array<double, 36> rowMajor(const Mat6& M) {
  boost::array<double, 36> a;
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) a[static_cast<std::size_t>(6 * r + c)] = M(r, c);
  return a;
}

}  // namespace

ros::Time rosTime(TimeNs t_ns) {
  ros::Time t;
  t.fromNSec(static_cast<std::uint64_t>(t_ns));
  return t;
}

boost::array<double, 36> rosPoseCovariance(const Mat6& P_O, const Mat3& R_G_O) {
  Mat6 J = Mat6::Zero();
  J.block<3, 3>(0, kPosePosOffset) = Mat3::Identity();
  J.block<3, 3>(3, kPoseRotOffset) = R_G_O;
  const Mat6 P = J * P_O * J.transpose();
  return rowMajor(0.5 * (P + P.transpose()));
}

nav_msgs::Odometry odometryMessage(const ImuRatePrediction& p, const Vec3& w_m_I, const Pose& T_I_O,
                                   double gyro_noise_variance, const Frames& frames) {
  nav_msgs::Odometry m;
  m.header.stamp = rosTime(p.t_ns);
  m.header.frame_id = frames.odom;
  m.child_frame_id = frames.base;
  m.pose.pose = rosPose(p.T_G_O);
  m.pose.covariance = rosPoseCovariance(p.P_O, p.T_G_O.R);
  const Vec3 w_I = w_m_I - p.x.b_g;
  const Mat3 R_O_G = p.T_G_O.R.transpose();
  setVector(m.twist.twist.linear, R_O_G * (p.x.v_G_I + p.x.R_G_I * w_I.cross(T_I_O.p)));
  setVector(m.twist.twist.angular, T_I_O.R.transpose() * w_I);
  Mat6 P_twist = Mat6::Zero();
  P_twist.topLeftCorner<3, 3>() = R_O_G * p.P_imu.block<3, 3>(ImuErr::kVel, ImuErr::kVel) * R_O_G.transpose();
  P_twist.bottomRightCorner<3, 3>() =
      T_I_O.R.transpose() *
      (p.P_imu.block<3, 3>(ImuErr::kBg, ImuErr::kBg) + gyro_noise_variance * Mat3::Identity()) * T_I_O.R;
  m.twist.covariance = rowMajor(0.5 * (P_twist + P_twist.transpose()));
  return m;
}

geometry_msgs::PoseWithCovarianceStamped keyframeMessage(const KeyframeEstimate& e, const Frames& frames) {
  geometry_msgs::PoseWithCovarianceStamped m;
  m.header.stamp = rosTime(e.t_ns);
  m.header.frame_id = frames.odom;
  m.pose.pose = rosPose(e.T_G_O);
  m.pose.covariance = rosPoseCovariance(e.P_O, e.T_G_O.R);
  return m;
}

geometry_msgs::PoseStamped poseMessage(TimeNs t_ns, const Pose& T_G_O, const Frames& frames) {
  geometry_msgs::PoseStamped m;
  m.header.stamp = rosTime(t_ns);
  m.header.frame_id = frames.odom;
  m.pose = rosPose(T_G_O);
  return m;
}

geometry_msgs::TransformStamped transformMessage(TimeNs t_ns, const Pose& T_G_O, const Frames& frames) {
  geometry_msgs::TransformStamped m;
  m.header.stamp = rosTime(t_ns);
  m.header.frame_id = frames.odom;
  m.child_frame_id = frames.base;
  setVector(m.transform.translation, T_G_O.p);
  const geometry_msgs::Pose pose = rosPose(T_G_O);
  m.transform.rotation = pose.orientation;
  return m;
}

}  // namespace skidvio::ros_node
