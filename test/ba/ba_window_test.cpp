#include "ba_test.h"

#include "circle_drive.h"
#include "tools/ba/ba_estimator.h"
#include "tools/ba/sliding_window.h"

using namespace skidvio;
using namespace skidvio::ba;

namespace {

EstimatorOptions circleOptions(const test::CircleDrive& drive) {
  EstimatorOptions o;
  o.kinematics.xi_prior = drive.xi;
  o.msckf.pixel_sigma = 1.0;
  return o;
}

Calibration circleCalibration(const test::CircleDrive& drive) { return {drive.T_I_O, drive.T_I_C, drive.camera}; }

std::vector<std::pair<std::int64_t, Vec2>> undistorted(const FeatureFrame& f, const CameraModel& camera) {
  std::vector<std::pair<std::int64_t, Vec2>> out;
  for (const FeatureObservation& o : f.features) out.emplace_back(o.feature_id, *camera.undistort(o.uv));
  return out;
}

// The samples in time order, a 10 Hz camera frame after the motion data up to its time.
void feed(BaEstimator& estimator, const test::CircleDrive& drive, const std::vector<ImuSample>& imu,
          const std::vector<WheelSample>& wheels, double duration_s) {
  std::size_t i_imu = 0, i_wheel = 0;
  for (int f = 0; f <= static_cast<int>(duration_s * 10.0); ++f) {
    const TimeNs t = fromSeconds(f / 10.0);
    while (i_imu < imu.size() && imu[i_imu].t_ns <= t) estimator.addImu(imu[i_imu++]);
    while (i_wheel < wheels.size() && wheels[i_wheel].t_ns <= t) estimator.addWheel(wheels[i_wheel++]);
    estimator.addFrame(drive.frame(f / 10.0));
  }
  estimator.finish();
}

}  // namespace

TEST_CASE("BA window on noiseless data: every solve returns to the truth from a perturbed start (1e-6 m)",
          "[ba][window]") {
  const test::CircleDrive drive;
  const EstimatorOptions options = circleOptions(drive);
  BaOptions ba;
  ba.window_keyframes = 6;
  ba.max_iterations = 30;
  const Calibration calib = circleCalibration(drive);
  const ImuPropagator propagator(options.propagation);
  SlidingWindow window(windowOptions(options, ba, calib, 0.1), propagator, drive.T_I_O, drive.T_I_C);
  const double duration = 6.0, dt_kf = 0.3;
  const std::vector<ImuSample> imu = drive.imu(duration + 0.5);
  const std::vector<WheelSample> wheels = drive.wheels(duration + 0.5);

  ImuState x0;
  x0.R_G_I = drive.T_G_I(0.0).R;
  x0.p_G_I = drive.T_G_I(0.0).p;
  x0.v_G_I = drive.v_G_I(0.0);
  Mat15 P = Mat15::Identity() * 1e-4;
  window.start(0, x0, P, drive.xi, MatX(options.kinematics.xi_prior_sigma.array().square().matrix().asDiagonal()),
               manifoldPrior(drive.T_G_O(0.0), options.manifold));
  window.addObservations(undistorted(drive.frame(0.0), *drive.camera));
  double worst_m = 0.0, worst_xi = 0.0;
  int max_landmarks = 0;
  for (int k = 1; k * dt_kf <= duration; ++k) {
    const double t = k * dt_kf;
    window.addKeyframe(fromSeconds(t), imu, wheels);
    window.addObservations(undistorted(drive.frame(t), *drive.camera));
    // Start the solve away from the (here exact) IMU prediction.
    WindowKeyframe& kf = window.newest();
    const Pose moved = boxplus(poseFromParams(kf.pose), (Vec6() << 0.01, -0.01, 0.02, 0.05, -0.04, 0.03).finished());
    poseToParams(moved, kf.pose);
    kf.speed_bias[0] += 0.05;
    kf.xi[XiIndex::alpha_l] += 0.01;
    const SolveReport report = window.solve();
    max_landmarks = std::max(max_landmarks, report.landmarks);
    CHECK(report.outliers_removed == 0);
    for (std::size_t i = 0; i < window.size(); ++i) {
      const WindowKeyframe& w = window.keyframe(i);
      const double err = (poseFromParams(w.pose).p - drive.T_G_I(toSeconds(w.t_ns)).p).norm();
      worst_m = std::max(worst_m, err);
      worst_xi = std::max(worst_xi, (window.xiOf(w) - drive.xi).cwiseAbs().maxCoeff());
    }
    if (static_cast<int>(window.size()) > ba.window_keyframes) window.marginalizeOldest();
  }
  INFO("worst position error " << worst_m << " m, xi " << worst_xi << ", landmarks up to " << max_landmarks);
  CHECK(max_landmarks > 20);
  CHECK(window.prior() != nullptr);
  CHECK(worst_m < 1e-6);
  CHECK(worst_xi < 1e-6);
}

// End to end the start is the filter's initializer's, whose tilt from a
// moving start is ~1e-4 rad off on this circle (its centripetal acceleration),
// and the prior holds that mean: the estimates stay within the initializer's
// error (1.2e-5 m at the first keyframe, 7e-5 m after 7 s) instead of 1e-6 m.
// The exactness of the solve itself is the window test above.
TEST_CASE("BA estimator on noiseless data: the estimates stay within the initializer's error of the truth",
          "[ba][estimator]") {
  const test::CircleDrive drive;
  const EstimatorOptions options = circleOptions(drive);
  BaOptions ba;
  ba.max_iterations = 20;
  BaEstimator estimator(options, ba, circleCalibration(drive));
  const double duration = 8.0;
  const std::vector<ImuSample> imu = drive.imu(duration);
  const std::vector<WheelSample> wheels = drive.wheels(duration);
  feed(estimator, drive, imu, wheels, duration);
  const std::vector<KeyframeEstimate> estimates = estimator.takeEstimates();
  REQUIRE(estimates.size() > 20);
  // G is O's pose at the initialization (yaw 0, origin at O).
  REQUIRE(!estimator.events().empty());
  const Pose T_Gtruth_G = drive.T_G_O(toSeconds(estimator.events().front().t_ns));
  double worst = 0.0;
  for (const KeyframeEstimate& e : estimates) {
    const Pose T_true = T_Gtruth_G.inverse() * drive.T_G_O(toSeconds(e.t_ns));
    worst = std::max(worst, (e.T_G_O.p - T_true.p).norm());
  }
  INFO("worst keyframe position error " << worst << " m over " << estimates.size() << " keyframes");
  CHECK(worst < 1e-4);
  CHECK(estimator.counters().frames_skipped > 0);
}

TEST_CASE("BA estimator on a parked robot: no drift, no keyframes beyond the stop's", "[ba][estimator][parked]") {
  test::CircleDrive drive;
  drive.speed_m_s = 0.0;
  drive.yaw_rate_rad_s = 0.0;
  EstimatorOptions options = circleOptions(drive);
  const ImuNoise& noise = options.propagation.noise;
  const double duration = 65.0, imu_rate = 200.0;
  std::vector<ImuSample> imu = drive.imu(duration, imu_rate);
  std::mt19937 rng(43);
  std::normal_distribution<double> n(0.0, 1.0);
  const Vec3 b_g(2e-4, -1e-4, 3e-4);
  for (ImuSample& s : imu) {
    // White noise of the configured densities at this rate, and a gyro bias.
    s.w_m += b_g + Vec3(n(rng), n(rng), n(rng)) * noise.sigma_gyro * std::sqrt(imu_rate);
    s.a_m += Vec3(n(rng), n(rng), n(rng)) * noise.sigma_accel * std::sqrt(imu_rate);
  }
  const std::vector<WheelSample> wheels = drive.wheels(duration);
  BaEstimator estimator(options, BaOptions(), circleCalibration(drive));
  feed(estimator, drive, imu, wheels, duration);
  const std::vector<KeyframeEstimate> estimates = estimator.takeEstimates();
  REQUIRE(!estimates.empty());
  // The first keyframe, the one at the stop, one per 30 s parked.
  CHECK(estimates.size() <= 4);
  CHECK(estimator.counters().zero_velocity_updates >= 1);
  const KeyframeEstimate& last = estimates.back();
  INFO("keyframes " << estimates.size() << ", last at " << toSeconds(last.t_ns) << " s: position "
                    << last.T_G_O.p.transpose() << ", velocity " << last.v_G_I.transpose() << ", gyro bias "
                    << last.b_g.transpose());
  CHECK(toSeconds(last.t_ns) > 60.0);
  CHECK(last.T_G_O.p.norm() < 0.005);
  CHECK(last.v_G_I.norm() < 0.005);
  CHECK((last.b_g - b_g).norm() < 1e-3);
}
