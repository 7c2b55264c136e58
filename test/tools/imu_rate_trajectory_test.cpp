#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <set>

#include "core/config_file.h"
#include "core/so3.h"
#include "support/simulated_dataset.h"
#include "support/temp_dir.h"
#include "tools/eval/trajectory_interpolation.h"
#include "tools/run/imu_rate_trajectory.h"
#include "tools/run/variant_run.h"
#include "tools/sim/dataset_export.h"
#include "tools/sim/simulator.h"

using namespace skidvio;

namespace {

StampedPose poseAt(TimeNs t_ns, double x) { return {t_ns, Pose(Mat3::Identity(), Vec3(x, 0.0, 0.0))}; }

std::vector<StampedPose> readTum(const std::filesystem::path& file) { return TumReader(file).readAll(); }

}  // namespace

TEST_CASE("trajectory_imu.tum: time order, one pose per time, the keyframe's pose wins", "[imu_rate]") {
  const test::TempDir dir;
  const std::filesystem::path file = dir.path() / "trajectory_imu.tum";
  ImuRateTrajectoryWriter writer(file);
  writer.addImuPose(poseAt(1'000, 1.0));
  writer.addImuPose(poseAt(2'000, 2.0));
  writer.addImuPose(poseAt(2'000, 2.5));      // a dropped sample repeats the time: ignored
  writer.addImuPose(poseAt(3'000, 3.0));      // predicted...
  writer.addKeyframePose(poseAt(3'000, 3.1));  // ...then updated at the same time: replaces it
  writer.addImuPose(poseAt(3'000, 3.2));      // a prediction after the update at its time: ignored
  writer.addKeyframePose(poseAt(3'500, 3.5));  // a keyframe between samples
  writer.addImuPose(poseAt(4'000, 4.0));
  CHECK(writer.rows() == 4);                  // the latest pose is held back
  writer.addKeyframePose(poseAt(2'500, 9.0));  // older than what was given: left out
  CHECK(writer.keyframesOutOfOrder() == 1);
  writer.close();

  const std::vector<StampedPose> poses = readTum(file);
  REQUIRE(poses.size() == 5);
  const std::vector<TimeNs> times = {1'000, 2'000, 3'000, 3'500, 4'000};
  const std::vector<double> xs = {1.0, 2.0, 3.1, 3.5, 4.0};
  for (std::size_t i = 0; i < poses.size(); ++i) {
    CHECK(poses[i].t_ns == times[i]);
    CHECK(poses[i].T.p.x() == Approx(xs[i]));
  }
}

TEST_CASE("trajectory_imu.tum: with a hold-back, a keyframe that comes after later samples goes in its place",
          "[imu_rate]") {
  const test::TempDir dir;
  const std::filesystem::path file = dir.path() / "trajectory_imu.tum";
  ImuRateTrajectoryWriter writer(file, 2.5e-6);  // 2'500 ns
  for (TimeNs t = 1'000; t <= 5'000; t += 1'000) writer.addImuPose(poseAt(t, 0.001 * static_cast<double>(t)));
  CHECK(writer.rows() == 2);                   // 1'000 and 2'000 are written; 3'000..5'000 held
  writer.addKeyframePose(poseAt(3'500, 9.0));  // 1.5 us before the latest: goes between 3'000 and 4'000
  writer.addKeyframePose(poseAt(4'000, 8.0));  // replaces the held prediction at 4'000
  writer.addKeyframePose(poseAt(1'500, 7.0));  // before every held pose: left out
  CHECK(writer.keyframesOutOfOrder() == 1);
  writer.close();
  const std::vector<StampedPose> poses = readTum(file);
  const std::vector<TimeNs> times = {1'000, 2'000, 3'000, 3'500, 4'000, 5'000};
  const std::vector<double> xs = {1.0, 2.0, 3.0, 9.0, 8.0, 5.0};
  REQUIRE(poses.size() == times.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    CHECK(poses[i].t_ns == times[i]);
    CHECK(poses[i].T.p.x() == Approx(xs[i]));
  }
}

TEST_CASE("run --imu-rate: a pose per IMU sample, the keyframes' updated poses, the rest of the run unchanged",
          "[imu_rate]") {
  const test::TempDir dir;
  const std::filesystem::path dataset = dir.path() / "data";
  const sim::SimulatedData data = test::writeBuiltinDataset(dataset, "short", 1);
  const RunConfig config = loadRunConfig((dataset / "config.yaml").string());

  const VariantResult plain = runIntoFolder(dataset, config, CameraSource::kAuto, dir.path() / "plain");
  const VariantResult rated =
      runIntoFolder(dataset, config, CameraSource::kAuto, dir.path() / "rated", {}, 1.0, /*imu_rate_trajectory=*/true);
  CHECK_FALSE(std::filesystem::exists(dir.path() / "plain" / "trajectory_imu.tum"));

  // The flag only adds a file: the keyframe outputs are byte for byte the same.
  for (const char* file : {"trajectory.tum", "xi.csv", "pose_cov.csv"}) {
    INFO(file);
    CHECK(dir.read("plain/" + std::string(file)) == dir.read("rated/" + std::string(file)));
  }
  const std::vector<StampedPose> keyframes = readTum(dir.path() / "rated" / "trajectory.tum");
  const std::vector<StampedPose> imu_rate = readTum(dir.path() / "rated" / "trajectory_imu.tum");
  REQUIRE(keyframes.size() > 50);

  // One pose per IMU sample from initialization on (the reader would have
  // rejected an out-of-order or repeated time), plus the keyframes between samples.
  std::set<TimeNs> imu_times;
  for (const ImuSample& s : data.imu)
    if (s.t_ns >= imu_rate.front().t_ns) imu_times.insert(s.t_ns);
  std::set<TimeNs> expected = imu_times;
  for (const StampedPose& k : keyframes) expected.insert(k.t_ns);
  std::set<TimeNs> got;
  for (const StampedPose& p : imu_rate) got.insert(p.t_ns);
  CHECK(got.size() == imu_rate.size());
  CHECK(got == expected);
  CHECK(imu_rate.size() > 10 * keyframes.size());  // 200 Hz IMU, keyframes a few Hz
  CHECK(toSeconds(imu_rate.front().t_ns - data.imu.front().t_ns) < 2.0);  // from initialization on

  // At each keyframe the file holds the updated pose, exactly as trajectory.tum.
  std::size_t j = 0;
  for (const StampedPose& k : keyframes) {
    while (j < imu_rate.size() && imu_rate[j].t_ns < k.t_ns) ++j;
    REQUIRE(j < imu_rate.size());
    REQUIRE(imu_rate[j].t_ns == k.t_ns);
    CHECK(imu_rate[j].T.p == k.T.p);
    CHECK(imu_rate[j].T.R.isApprox(k.T.R, 1e-12));
  }

  // Between keyframes the prediction follows the truth about as well as the
  // keyframes do (a wrong frame or a missing T_I_O would put it 0.2 m off).
  struct Errors {
    double rms_m = 0.0, max_m = 0.0, rms_deg = 0.0, max_deg = 0.0;
  };
  auto againstTruth = [&](const std::vector<StampedPose>& trajectory) {
    Errors e;
    int n = 0;
    for (const StampedPose& p : trajectory) {
      const std::optional<Pose> T_true = interpolatePose(data.groundtruth, p.t_ns);
      if (!T_true) continue;
      const double m = (T_true->p - p.T.p).norm(), deg = Log(T_true->R.transpose() * p.T.R).norm() * 180.0 / M_PI;
      e.rms_m += m * m, e.rms_deg += deg * deg, ++n;
      e.max_m = std::max(e.max_m, m), e.max_deg = std::max(e.max_deg, deg);
    }
    e.rms_m = std::sqrt(e.rms_m / n), e.rms_deg = std::sqrt(e.rms_deg / n);
    return e;
  };
  const Errors at_keyframes = againstTruth(keyframes), at_imu_rate = againstTruth(imu_rate);
  INFO("against the truth: IMU rate RMS " << at_imu_rate.rms_m << " m, " << at_imu_rate.rms_deg << " deg, max "
                                          << at_imu_rate.max_m << " m, " << at_imu_rate.max_deg
                                          << " deg; keyframes RMS " << at_keyframes.rms_m << " m, "
                                          << at_keyframes.rms_deg << " deg, max " << at_keyframes.max_m << " m, "
                                          << at_keyframes.max_deg << " deg");
  CHECK(at_imu_rate.rms_m < 1.2 * at_keyframes.rms_m + 0.01);
  CHECK(at_imu_rate.rms_deg < 1.2 * at_keyframes.rms_deg + 0.05);
  CHECK(at_imu_rate.max_m < at_keyframes.max_m + 0.02);
  CHECK(at_imu_rate.max_deg < at_keyframes.max_deg + 0.1);
  // Continuous but for the keyframes' corrections: centimetres per 5 ms step.
  double largest_step_m = 0.0;
  for (std::size_t i = 1; i < imu_rate.size(); ++i)
    largest_step_m = std::max(largest_step_m, (imu_rate[i].T.p - imu_rate[i - 1].T.p).norm());
  CHECK(largest_step_m < 0.1);

  // The report evaluates the keyframe trajectory either way.
  REQUIRE(plain.accuracy);
  REQUIRE(rated.accuracy);
  CHECK(rated.accuracy->keyframes_matched == plain.accuracy->keyframes_matched);
  CHECK(rated.accuracy->ate_se3.translation_m.rmse == plain.accuracy->ate_se3.translation_m.rmse);
}
