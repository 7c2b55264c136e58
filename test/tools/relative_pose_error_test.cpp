#include <catch2/catch.hpp>

#include <cmath>

#include "tools/eval/relative_pose_error.h"

using namespace skidvio;

namespace {

/// Pairs from two pose lists at 10 Hz (index = time).
AssociatedPoses pairs(const std::vector<Pose>& est, const std::vector<Pose>& gt) {
  AssociatedPoses a;
  for (std::size_t i = 0; i < gt.size(); ++i) {
    a.t_ns.push_back(fromSeconds(0.1 * static_cast<double>(i)));
    a.est.push_back(est[i]);
    a.gt.push_back(gt[i]);
  }
  return a;
}

/// Straight truth along x, one pose every `spacing` m, `n` poses.
std::vector<Pose> straightLine(int n, double spacing) {
  std::vector<Pose> out;
  for (int i = 0; i < n; ++i) out.emplace_back(Mat3::Identity(), Vec3(spacing * i, 0.0, 0.0));
  return out;
}

}  // namespace

TEST_CASE("RPE of a constant scale drift is that drift in percent on every segment", "[eval]") {
  // 200 m straight at 0.5 m spacing; the estimate travels 1% too far.
  const std::vector<Pose> gt = straightLine(401, 0.5);
  std::vector<Pose> est;
  for (const Pose& T : gt) est.emplace_back(T.R, Vec3(1.01 * T.p));
  const RelativePoseError rpe = relativePoseError(pairs(est, gt));
  REQUIRE(rpe.lengths.size() == 4);
  const int expected_counts[] = {381, 361, 301, 201};  // starts i with i + L/0.5 <= 400
  for (std::size_t k = 0; k < 4; ++k) {
    const RpeSegments& s = rpe.lengths[k];
    CHECK(s.length_m == defaultRpeSegmentLengths()[k]);
    CHECK(s.translation_m.count == expected_counts[k]);
    CHECK(s.translation_percent.mean == Approx(1.0).epsilon(1e-9));
    CHECK(s.translation_percent.rmse == Approx(1.0).epsilon(1e-9));
    CHECK(s.translation_percent.max == Approx(1.0).epsilon(1e-9));
    CHECK(s.translation_m.mean == Approx(0.01 * s.length_m).epsilon(1e-9));
    CHECK(s.rotation_deg_per_m.max < 1e-9);
  }
  CHECK(rpe.segment_count == 381 + 361 + 301 + 201);
  CHECK(rpe.translation_percent_mean == Approx(1.0).epsilon(1e-9));
}

TEST_CASE("RPE of a constant heading drift rate gives that rate in deg/m", "[eval]") {
  // Truth: straight along x. Estimate: the same distances driven on an arc of
  // curvature c (heading drifts c rad per metre). Every segment of length L
  // then has rotation error c L and translation error |chord(L) - L e_x|.
  const double c = 0.2 * M_PI / 180.0;  // 0.2 deg/m
  const double spacing = 0.25;
  const std::vector<Pose> gt = straightLine(801, spacing);
  std::vector<Pose> est;
  for (int i = 0; i < 801; ++i) {
    const double d = spacing * i, th = c * d;
    est.emplace_back(Mat3(Eigen::AngleAxisd(th, Vec3::UnitZ())), Vec3(std::sin(th) / c, (1.0 - std::cos(th)) / c, 0.0));
  }
  const RelativePoseError rpe = relativePoseError(pairs(est, gt), {10.0, 50.0});
  for (const RpeSegments& s : rpe.lengths) {
    const double L = s.length_m;
    const double chord_error = Vec2(std::sin(c * L) / c - L, (1.0 - std::cos(c * L)) / c).norm();
    CHECK(s.translation_m.count == 801 - static_cast<int>(L / spacing));
    CHECK(s.rotation_deg_per_m.mean == Approx(0.2).epsilon(1e-9));
    CHECK(s.rotation_deg_per_m.rmse == Approx(0.2).epsilon(1e-9));
    CHECK(s.rotation_deg.max == Approx(0.2 * L).epsilon(1e-9));
    CHECK(s.translation_percent.mean == Approx(100.0 * chord_error / L).epsilon(1e-9));
    CHECK(s.translation_percent.max == Approx(100.0 * chord_error / L).epsilon(1e-9));
  }
  CHECK(rpe.rotation_deg_per_m_mean == Approx(0.2).epsilon(1e-9));

  // A rigid transform of the estimate (any alignment) changes nothing.
  const Pose T(Exp(Vec3(0.3, -0.2, 1.0)), Vec3(5.0, -3.0, 2.0));
  std::vector<Pose> moved;
  for (const Pose& P : est) moved.push_back(T * P);
  const RelativePoseError rpe_moved = relativePoseError(pairs(moved, gt), {10.0, 50.0});
  for (std::size_t k = 0; k < 2; ++k) {
    CHECK(rpe_moved.lengths[k].translation_percent.mean ==
          Approx(rpe.lengths[k].translation_percent.mean).epsilon(1e-9));
    CHECK(rpe_moved.lengths[k].rotation_deg_per_m.mean ==
          Approx(rpe.lengths[k].rotation_deg_per_m.mean).epsilon(1e-9));
  }
}

TEST_CASE("RPE segment ends at the first pose at least L along the truth, normalized by L", "[eval]") {
  // Truth at path distances 0, 4, 8, 12, 16 m: for L = 10 the segment from 0 ends
  // at 12 m (index 3), from 4 m at 16 m (index 4); later starts have none.
  const std::vector<Pose> gt = straightLine(5, 4.0);
  std::vector<Pose> est = gt;
  est[3].p.y() += 0.6;  // only segment 0 -> 3 sees an error: 0.6 m of a nominal 10 m
  est[4].p.y() += 0.0;
  const RelativePoseError rpe = relativePoseError(pairs(est, gt), {10.0, 100.0});
  const RpeSegments& s = rpe.lengths[0];
  REQUIRE(s.translation_m.count == 2);
  CHECK(s.translation_m.max == Approx(0.6));
  CHECK(s.translation_percent.max == Approx(6.0));  // 100 * 0.6 / 10 (not / 12)
  CHECK(s.translation_percent.mean == Approx(3.0));
  CHECK(s.translation_percent.rmse == Approx(std::sqrt(18.0)));
  CHECK(s.translation_percent.median == Approx(3.0));
  CHECK(rpe.lengths[1].translation_m.count == 0);  // 16 m of path: no 100 m segment
  CHECK(rpe.segment_count == 2);
  // Every second start only.
  CHECK(relativePoseError(pairs(est, gt), {10.0}, 2).lengths[0].translation_m.count == 1);
  CHECK_THROWS_AS(relativePoseError(pairs(est, gt), {0.0}), std::invalid_argument);
}
