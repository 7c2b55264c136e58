#include "tools/eval/gps_error.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "tools/eval/trajectory_interpolation.h"

using namespace skidvio;

namespace {

/// A curved drive, one pose every 0.1 s for 60 s.
std::vector<StampedPose> curvedDrive() {
  std::vector<StampedPose> out;
  for (int i = 0; i <= 600; ++i) {
    const double t = 0.1 * i;
    out.push_back({fromSeconds(t), Pose(Mat3(Eigen::AngleAxisd(0.05 * t, Vec3::UnitZ())),
                                        Vec3(10.0 * std::sin(0.05 * t), 10.0 * (1.0 - std::cos(0.05 * t)), 0.01 * t))});
  }
  return out;
}

}  // namespace

TEST_CASE("GPS RMSE of a known constant offset, per axis and horizontal", "[eval]") {
  const std::vector<StampedPose> est = curvedDrive();
  const Vec3 offset(0.3, -0.4, 0.1);
  std::vector<GpsSample> gps;
  for (int s = 0; s <= 60; ++s) gps.push_back({fromSeconds(s), est[static_cast<std::size_t>(10 * s)].T.p + offset});
  gps.push_back({fromSeconds(70.0), Vec3::Zero()});  // after the estimate ends: skipped

  const GpsError none = gpsError(est, gps, Alignment::kNone);
  CHECK(none.count == 61);
  CHECK(none.skipped == 1);
  CHECK(none.rmse_xyz.x() == Approx(0.3));
  CHECK(none.rmse_xyz.y() == Approx(0.4));
  CHECK(none.rmse_xyz.z() == Approx(0.1));
  CHECK(none.rmse_horizontal == Approx(0.5));
  CHECK(none.error_m.rmse == Approx(offset.norm()));
  CHECK(none.error_m.max == Approx(offset.norm()));

  // An alignment absorbs a constant offset (and a yaw).
  CHECK(gpsError(est, gps, Alignment::kPosYaw).error_m.rmse < 1e-9);
  CHECK(gpsError(est, gps, Alignment::kSe3).error_m.rmse < 1e-9);
  std::vector<StampedPose> turned = est;
  const Pose yaw(Mat3(Eigen::AngleAxisd(0.7, Vec3::UnitZ())), Vec3(2.0, 1.0, 0.0));
  for (StampedPose& s : turned) s.T = yaw * s.T;
  const GpsError posyaw = gpsError(turned, gps, Alignment::kPosYaw);
  CHECK(posyaw.error_m.rmse < 1e-9);
  CHECK(gpsError(turned, gps, Alignment::kNone).error_m.rmse > 1.0);
}

TEST_CASE("GPS RMSE interpolates the estimate linearly at the GPS stamps", "[eval]") {
  const std::vector<StampedPose> est = {{fromSeconds(0.0), Pose(Mat3::Identity(), Vec3(0.0, 0.0, 0.0))},
                                        {fromSeconds(1.0), Pose(Mat3::Identity(), Vec3(1.0, 2.0, 3.0))},
                                        {fromSeconds(3.0), Pose(Mat3::Identity(), Vec3(1.0, 2.0, 5.0))}};
  // The truth is on the interpolated path plus 0.2 m in x at 0.25 s, -0.2 m at 2.5 s.
  const std::vector<GpsSample> gps = {{fromSeconds(0.25), Vec3(0.25 + 0.2, 0.5, 0.75)},
                                      {fromSeconds(2.5), Vec3(1.0 - 0.2, 2.0, 4.5)}};
  const GpsError e = gpsError(est, gps, Alignment::kNone);
  REQUIRE(e.count == 2);
  CHECK(e.rmse_xyz.x() == Approx(0.2));
  CHECK(e.rmse_xyz.y() == Approx(0.0).margin(1e-12));
  CHECK(e.rmse_xyz.z() == Approx(0.0).margin(1e-12));
  // A gap longer than max_gap_s is not interpolated over.
  CHECK(gpsError(est, gps, Alignment::kNone, 1.5).count == 1);

  // Pose interpolation: geodesic rotation, exact at the samples.
  const std::vector<StampedPose> turn = {{0, Pose()},
                                         {fromSeconds(2.0), Pose(Exp(Vec3(0.0, 0.0, 1.0)), Vec3(2.0, 0.0, 0.0))}};
  const std::optional<Pose> mid = interpolatePose(turn, fromSeconds(0.5));
  REQUIRE(mid);
  CHECK(boxminus(*mid, Pose(Exp(Vec3(0.0, 0.0, 0.25)), Vec3(0.5, 0.0, 0.0))).norm() < 1e-12);
  CHECK(boxminus(*interpolatePose(turn, fromSeconds(2.0)), turn[1].T).norm() == 0.0);
  CHECK_FALSE(interpolatePose(turn, fromSeconds(2.1)));
  CHECK_FALSE(interpolatePosition(turn, -1));
}
