#include <catch2/catch.hpp>

#include <random>

#include "tools/eval/trajectory_metrics.h"

using namespace skidvio;

namespace {

std::vector<StampedPose> spiral(int n, double dt_s = 0.1) {
  std::vector<StampedPose> out;
  for (int i = 0; i < n; ++i) {
    const double t = i * dt_s;
    out.push_back({fromSeconds(t), Pose(Exp(Vec3(0.1 * std::sin(t), 0.05 * t, 0.3 * t)),
                                        Vec3(3.0 * std::cos(0.2 * t), 2.0 * std::sin(0.3 * t), 0.1 * t))});
  }
  return out;
}

std::vector<StampedPose> transformed(const std::vector<StampedPose>& in, const Pose& T) {
  std::vector<StampedPose> out = in;
  for (StampedPose& s : out) s.T = T * s.T;
  return out;
}

}  // namespace

TEST_CASE("association pairs nearest timestamps within the tolerance", "[eval]") {
  const auto gt = spiral(100, 0.01);  // 100 Hz
  std::vector<StampedPose> est = {{fromSeconds(0.203), Pose()}, {fromSeconds(0.2095), Pose()},
                                  {fromSeconds(5.0), Pose()}};
  const AssociatedPoses a = associateByTime(est, gt, 0.004);
  REQUIRE(a.t_ns.size() == 2);  // 5.0 s is beyond the truth
  CHECK((a.gt[0].p - gt[20].T.p).norm() == 0.0);
  CHECK((a.gt[1].p - gt[21].T.p).norm() == 0.0);
  CHECK(associateByTime(est, gt, 0.001).t_ns.size() == 1);
}

TEST_CASE("SE3 and pos-yaw alignment recover the transform", "[eval]") {
  const auto gt = spiral(200);
  const Pose T_se3(Exp(Vec3(0.2, -0.1, 0.7)), Vec3(1.0, -2.0, 0.5));
  const Pose T_yaw(Exp(Vec3(0.0, 0.0, -1.1)), Vec3(-0.3, 0.4, 2.0));
  // The estimate is the truth seen through T^-1; aligning must give back T.
  const AssociatedPoses a = associateByTime(transformed(gt, T_se3.inverse()), gt);
  const Pose found = alignTrajectory(a, Alignment::kSe3);
  CHECK(boxminus(found, T_se3).norm() < 1e-9);
  const AbsoluteTrajectoryError ate = absoluteTrajectoryError(a, Alignment::kSe3);
  CHECK(ate.translation_m.rmse < 1e-9);
  CHECK(ate.rotation_deg.max < 1e-6);
  CHECK(absoluteTrajectoryError(a, Alignment::kNone).translation_m.rmse > 1.0);

  const AssociatedPoses b = associateByTime(transformed(gt, T_yaw.inverse()), gt);
  CHECK(boxminus(alignTrajectory(b, Alignment::kPosYaw), T_yaw).norm() < 1e-9);
  // A roll can not be removed by the yaw alignment.
  const AssociatedPoses c = associateByTime(transformed(gt, T_se3.inverse()), gt);
  CHECK(absoluteTrajectoryError(c, Alignment::kPosYaw).translation_m.rmse > 0.05);
}

TEST_CASE("ATE statistics of a known error", "[eval]") {
  const auto gt = spiral(4);
  auto est = gt;
  const double errors[] = {0.0, 1.0, 2.0, 3.0};
  for (int i = 0; i < 4; ++i) est[i].T.p += Vec3(0.0, errors[i], 0.0);
  const AbsoluteTrajectoryError ate = absoluteTrajectoryError(associateByTime(est, gt), Alignment::kNone);
  CHECK(ate.translation_m.rmse == Approx(std::sqrt(14.0 / 4.0)));
  CHECK(ate.translation_m.mean == Approx(1.5));
  CHECK(ate.translation_m.median == Approx(1.5));
  CHECK(ate.translation_m.max == Approx(3.0));
  CHECK(finalDrift(associateByTime(est, gt)).isApprox(Vec3(0.0, 3.0, 0.0)));
}

TEST_CASE("NEES of a one-sigma error is one per axis, and averages to 3 for Gaussian errors", "[eval]") {
  Mat6 P = Mat6::Zero();
  P.diagonal() << 0.01, 0.04, 0.09, 1.0, 4.0, 9.0;
  const Pose est(Exp(Vec3(0.3, 0.2, 0.1)), Vec3(1.0, 2.0, 3.0));
  // Truth one sigma away along one rotation axis (right perturbation) and one position axis.
  const Pose gt(est.R * Exp(Vec3(0.0, 0.2, 0.0)), est.p + Vec3(0.0, 0.0, 3.0));
  const PoseNees n = poseNees(est, P, gt);
  CHECK(n.orientation == Approx(1.0));
  CHECK(n.position == Approx(1.0));
  CHECK(n.pose == Approx(2.0));  // both errors, no correlation

  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  double sum_pos = 0.0, sum_rot = 0.0, sum_pose = 0.0;
  const int runs = 20000;
  for (int i = 0; i < runs; ++i) {
    Vec6 d;
    for (int k = 0; k < 6; ++k) d(k) = g(rng) * std::sqrt(P(k, k));
    const PoseNees s = poseNees(est, P, boxplus(est, d));
    sum_pos += s.position;
    sum_rot += s.orientation;
    sum_pose += s.pose;
  }
  CHECK(sum_pos / runs == Approx(3.0).epsilon(0.03));
  CHECK(sum_rot / runs == Approx(3.0).epsilon(0.03));
  CHECK(sum_pose / runs == Approx(6.0).epsilon(0.03));
}
