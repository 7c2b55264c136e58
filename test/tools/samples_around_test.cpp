// The samples kept around the estimate's stamps (tools/eval/samples_around.h)
// give every truth lookup of the evaluation exactly what the whole stream
// gives: nearest-pose association, interpolation (NEES, GPS) and the xi truth.
#include <catch2/catch.hpp>

#include <algorithm>
#include <random>

#include "tools/eval/samples_around.h"
#include "tools/eval/trajectory_alignment.h"
#include "tools/eval/trajectory_interpolation.h"
#include "tools/eval/trajectory_nees.h"
#include "tools/eval/xi_error.h"

using namespace skidvio;

namespace {

constexpr TimeNs kMs = 1'000'000;

/// A truth at 200 Hz from 1 s to 61 s with a 0.5 s gap at 30 s, moving and turning.
std::vector<StampedPose> truth() {
  std::vector<StampedPose> out;
  for (TimeNs t = 1000 * kMs; t <= 61'000 * kMs; t += 5 * kMs) {
    if (t > 30'000 * kMs && t < 30'500 * kMs) continue;
    const double s = toSeconds(t);
    out.push_back({t, Pose(Mat3(Eigen::AngleAxisd(0.1 * s, Vec3(0.2, 0.1, 1.0).normalized())),
                           Vec3(std::cos(0.05 * s), std::sin(0.05 * s), 0.01 * s))});
  }
  return out;
}

/// Keyframe-like stamps: before, inside (some exactly on truth samples, some repeated) and after the truth.
std::vector<TimeNs> stamps() {
  std::mt19937 rng(7);
  std::uniform_int_distribution<TimeNs> step(1 * kMs, 400 * kMs);
  std::vector<TimeNs> out = {990 * kMs, 995 * kMs, 1000 * kMs};
  for (TimeNs t = 1000 * kMs; t < 61'000 * kMs; t += step(rng)) {
    out.push_back(t);
    if (t % 3 == 0) out.push_back(t);
  }
  for (TimeNs t : {20'000 * kMs, 30'200 * kMs, 61'000 * kMs, 61'004 * kMs, 62'000 * kMs}) out.push_back(t);
  std::sort(out.begin(), out.end());
  return out;
}

template <typename Sample>
std::vector<Sample> around(const std::vector<Sample>& all, const std::vector<TimeNs>& t_ns) {
  SamplesAround<Sample> a(t_ns);
  for (const Sample& s : all) a.add(s);
  CHECK(a.count() == all.size());
  return a.take();
}

}  // namespace

TEST_CASE("samples around the stamps: association and interpolation as on the whole truth", "[eval][memory]") {
  const std::vector<StampedPose> gt = truth();
  const std::vector<TimeNs> t_ns = stamps();
  const std::vector<StampedPose> kept = around(gt, t_ns);
  CHECK(kept.size() <= 2 * t_ns.size() + 2);
  CHECK(kept.size() < gt.size() / 10);
  CHECK(kept.front().t_ns == gt.front().t_ns);
  CHECK(kept.back().t_ns == gt.back().t_ns);

  std::vector<StampedPose> est;
  for (TimeNs t : t_ns) {
    if (!est.empty() && est.back().t_ns == t) continue;  // an estimate has strictly increasing stamps
    est.push_back({t, Pose(Mat3::Identity(), Vec3(0.001 * toSeconds(t), 0.0, 0.0))});
  }
  const AssociatedPoses full = associateByTime(est, gt, 0.01), sub = associateByTime(est, kept, 0.01);
  REQUIRE(full.t_ns.size() > 100);
  CHECK(sub.t_ns == full.t_ns);
  for (std::size_t i = 0; i < full.gt.size(); ++i) {
    CHECK(sub.gt[i].p == full.gt[i].p);
    CHECK(sub.gt[i].R == full.gt[i].R);
  }
  int interpolated = 0;
  for (TimeNs t : t_ns) {
    const std::optional<Pose> a = interpolatePose(gt, t, 0.1), b = interpolatePose(kept, t, 0.1);
    REQUIRE(a.has_value() == b.has_value());
    if (!a) continue;
    ++interpolated;
    CHECK(a->p == b->p);
    CHECK(a->R == b->R);
  }
  CHECK(interpolated > 100);

  std::vector<StampedPoseCovariance> cov;
  for (const StampedPose& e : est) cov.push_back({e.t_ns, 0.01 * Mat6::Identity()});
  const TrajectoryNees n_full = trajectoryNees(est, cov, gt), n_sub = trajectoryNees(est, cov, kept);
  CHECK(n_sub.count == n_full.count);
  CHECK(n_sub.skipped_no_pose == n_full.skipped_no_pose);
  CHECK(n_sub.pose.mean == n_full.pose.mean);
}

TEST_CASE("samples around the stamps: the xi truth lookup as on the whole truth", "[eval][memory]") {
  std::vector<StampedXi> truth_xi, est;
  for (TimeNs t = 1000 * kMs; t <= 61'000 * kMs; t += 10 * kMs)
    truth_xi.push_back({t, Xi(0.01 * toSeconds(t), 0.3, -0.3, 1.0 + 0.001 * toSeconds(t), 1.0), std::nullopt});
  for (TimeNs t : stamps()) {
    if (!est.empty() && est.back().t_ns == t) continue;
    est.push_back({t, Xi(0.0, 0.31, -0.29, 1.0, 1.0), Vec5::Constant(0.01)});
  }
  std::vector<TimeNs> est_t_ns;
  for (const StampedXi& e : est) est_t_ns.push_back(e.t_ns);
  const XiError full = xiError(est, truth_xi), sub = xiError(est, around(truth_xi, est_t_ns));
  CHECK(sub.count == full.count);
  CHECK(sub.skipped == full.skipped);
  for (std::size_t k = 0; k < full.components.size(); ++k) {
    CHECK(sub.components[k].abs_error.rmse == full.components[k].abs_error.rmse);
    CHECK(sub.components[k].final_error == full.components[k].final_error);
  }
}

TEST_CASE("samples around no stamps: the first and the last", "[eval][memory]") {
  SamplesAround<StampedPose> a({});
  for (TimeNs t = 0; t < 10; ++t) a.add({t, Pose()});
  const std::vector<StampedPose> kept = a.take();
  REQUIRE(kept.size() == 2);
  CHECK(kept.front().t_ns == 0);
  CHECK(kept.back().t_ns == 9);
}
