// The node's ROS messages (tools/ros/ros_messages.h): frames and the
// covariance conventions, against values worked out by hand.
#include <catch2/catch.hpp>

#include "core/so3.h"
#include "tools/ros/node_options.h"
#include "tools/ros/ros_messages.h"

using namespace skidvio;
using namespace skidvio::ros_node;

namespace {

Mat6 diagonal(double a, double b, double c, double d, double e, double f) {
  return (Vec6() << a, b, c, d, e, f).finished().asDiagonal();
}

double at(const boost::array<double, 36>& m, int r, int c) { return m[static_cast<std::size_t>(6 * r + c)]; }

}  // namespace

TEST_CASE("ROS pose covariance: position first, rotation about the parent frame's axes", "[ros]") {
  // skidvio: [dtheta_O (in O); dp_G_O]. A yaw of 90 deg turns O's x into G's y.
  const Mat3 R_G_O = Exp(Vec3(0.0, 0.0, M_PI / 2));
  const boost::array<double, 36> P = rosPoseCovariance(diagonal(1, 2, 3, 4, 5, 6), R_G_O);
  CHECK(at(P, 0, 0) == Approx(4));  // x
  CHECK(at(P, 1, 1) == Approx(5));
  CHECK(at(P, 2, 2) == Approx(6));
  CHECK(at(P, 3, 3) == Approx(2));  // about G's x: O's y
  CHECK(at(P, 4, 4) == Approx(1));  // about G's y: O's x
  CHECK(at(P, 5, 5) == Approx(3));
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c)
      if (r != c) CHECK(at(P, r, c) == Approx(0).margin(1e-12));

  // A correlation of O's roll with x moves with the blocks.
  Mat6 P_O = diagonal(1, 1, 1, 1, 1, 1);
  P_O(0, 3) = P_O(3, 0) = 0.5;  // dtheta_O.x with dp.x
  const boost::array<double, 36> Q = rosPoseCovariance(P_O, Mat3::Identity());
  CHECK(at(Q, 0, 3) == Approx(0.5));
  CHECK(at(Q, 3, 0) == Approx(0.5));
}

TEST_CASE("ROS odometry: pose in odom, twist of the base in the base frame", "[ros]") {
  ImuRatePrediction p;
  p.t_ns = 1'500'000'000'123;
  p.x.R_G_I = Exp(Vec3(0.0, 0.0, M_PI / 2));
  p.x.v_G_I = Vec3(0.0, 2.0, 0.0);  // along G's y: the base's forward direction
  p.x.b_g = Vec3(0.0, 0.0, 0.1);
  const Pose T_I_O(Mat3::Identity(), Vec3(-0.5, 0.0, 0.0));  // the base 0.5 m behind the IMU
  p.T_G_O = p.x.pose() * T_I_O;
  p.P_imu = Mat15::Identity() * 0.01;
  p.P_O = diagonal(1, 2, 3, 4, 5, 6);
  const nav_msgs::Odometry m = odometryMessage(p, Vec3(0.0, 0.0, 0.6), T_I_O, 1e-4, Frames{"odom", "base"});
  CHECK(m.header.stamp.toNSec() == 1'500'000'000'123u);
  CHECK(m.header.frame_id == "odom");
  CHECK(m.child_frame_id == "base");
  CHECK(m.pose.pose.position.x == Approx(0.0).margin(1e-12));
  CHECK(m.pose.pose.position.y == Approx(-0.5));
  CHECK(m.pose.pose.orientation.z == Approx(std::sqrt(0.5)));
  // Yaw rate 0.5 rad/s (0.6 measured, 0.1 bias); the base, 0.5 m behind,
  // moves at 2 m/s forward and 0.5 * 0.5 = 0.25 m/s to the right.
  CHECK(m.twist.twist.angular.z == Approx(0.5));
  CHECK(m.twist.twist.linear.x == Approx(2.0));
  CHECK(m.twist.twist.linear.y == Approx(-0.25));
  CHECK(m.twist.covariance[0] == Approx(0.01));
  CHECK(m.twist.covariance[35] == Approx(0.01 + 1e-4));
}

TEST_CASE("node options: ranges are checked, naming the parameter", "[ros]") {
  NodeOptions o;
  CHECK_NOTHROW(checkNodeOptions(o));
  o.live.window_s = -1.0;
  CHECK_THROWS_WITH(checkNodeOptions(o), Catch::Contains("~window_s"));
  o = NodeOptions();
  o.base_frame = o.odom_frame;
  CHECK_THROWS_WITH(checkNodeOptions(o), Catch::Contains("~base_frame"));
  o = NodeOptions();
  o.status_rate_hz = 0.0;
  CHECK_THROWS_WITH(checkNodeOptions(o), Catch::Contains("~status_rate_hz"));
}
