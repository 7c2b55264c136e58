#include <catch2/catch.hpp>

#include "tools/eval/trajectory_nees.h"

using namespace skidvio;

TEST_CASE("trajectory NEES uses the covariance with its cross terms and interpolated truth", "[eval]") {
  // Truth at 0 and 1 s moving along x; the estimate at 0.5 s, 0.1 m too far in x.
  const std::vector<StampedPose> gt = {{0, Pose(Mat3::Identity(), Vec3(0.0, 0.0, 0.0))},
                                       {fromSeconds(1.0), Pose(Mat3::Identity(), Vec3(2.0, 0.0, 0.0))}};
  const std::vector<StampedPose> est = {{fromSeconds(0.5), Pose(Mat3::Identity(), Vec3(1.1, 0.0, 0.0))},
                                        {fromSeconds(2.0), Pose()}};
  // sigma_x = 0.1 m, correlated with yaw (rho = 0.5), no yaw error:
  // pose NEES = d^T P^-1 d with d = [0,0,0,-0.1,0,0] = (0.1/0.1)^2 / (1 - rho^2).
  Mat6 P = Mat6::Identity() * 0.01;
  const double rho = 0.5;
  P(2, 3) = P(3, 2) = rho * 0.1 * 0.1;
  std::vector<StampedPoseCovariance> cov = {{fromSeconds(0.5), P}};
  TrajectoryNees n = trajectoryNees(est, cov, gt, 0.01, 1.0);
  REQUIRE(n.count == 1);
  CHECK(n.position.mean == Approx(1.0));
  CHECK(n.orientation.mean == Approx(0.0).margin(1e-12));
  CHECK(n.pose.mean == Approx(1.0 / (1.0 - rho * rho)));

  // A covariance without an estimate pose nearby, one past the truth, one singular.
  cov.push_back({fromSeconds(1.5), P});
  cov.push_back({fromSeconds(2.0), P});
  n = trajectoryNees(est, cov, gt, 0.01, 1.0);
  CHECK(n.count == 1);
  CHECK(n.skipped_no_pose == 2);
  CHECK(trajectoryNees(est, cov, gt).skipped_no_pose == 3);  // truth samples 1 s apart > default 0.1 s gap
  std::vector<StampedPoseCovariance> singular = {{fromSeconds(0.5), Mat6::Zero()}};
  n = trajectoryNees(est, singular, gt, 0.01, 1.0);
  CHECK(n.count == 0);
  CHECK(n.skipped_singular == 1);
}
