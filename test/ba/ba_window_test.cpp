#include "ba_test.h"

#include <cstdlib>
#include <random>

#include "circle_drive.h"
#include "support/key_effect_run.h"
#include "tools/ba/ba_estimator.h"
#include "tools/ba/marginalization.h"
#include "tools/ba/odometry_factor.h"
#include "tools/ba/pose_manifold.h"
#include "tools/ba/random_walk_factors.h"
#include "tools/ba/reprojection_factor.h"
#include "tools/ba/capture_time_reprojection.h"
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

// Starts the window at the circle's true state at t = 0 (IMU covariance
// 1e-4 I, xi's prior sigma, the manifold's prior).
void startAtTruth(SlidingWindow& window, const test::CircleDrive& drive, const EstimatorOptions& options) {
  ImuState x0;
  x0.R_G_I = drive.T_G_I(0.0).R;
  x0.p_G_I = drive.T_G_I(0.0).p;
  x0.v_G_I = drive.v_G_I(0.0);
  window.start(0, x0, Mat15::Identity() * 1e-4, drive.xi,
               MatX(options.kinematics.xi_prior_sigma.array().square().matrix().asDiagonal()),
               manifoldPrior(drive.T_G_O(0.0), options.manifold));
}

// The `ba:` section read from the config with `overrides` ("ba.key=value").
BaOptions baWith(const std::vector<std::string>& overrides) { return test::simRobotConfig(overrides).ba; }

// A window of the circle drive over `duration_s` (a keyframe each 0.3 s),
// each solve started off the truth, and the last solve's report.
struct CircleWindow {
  std::unique_ptr<ImuPropagator> propagator;
  std::unique_ptr<SlidingWindow> window;
  SolveReport last;
};

// A window of the circle drive with its first keyframe at the truth.
CircleWindow startedWindow(const BaOptions& ba) {
  const test::CircleDrive drive;
  const EstimatorOptions options = circleOptions(drive);
  CircleWindow w;
  w.propagator = std::make_unique<ImuPropagator>(options.propagation);
  w.window = std::make_unique<SlidingWindow>(windowOptions(options, ba, circleCalibration(drive), 0.1), *w.propagator,
                                             drive.T_I_O, drive.T_I_C);
  // Noiseless wheels: what BaEstimator's wheel-noise meter measures, so no common-mode compensation.
  w.window->setMeasuredSpeedDensity(0.0);
  startAtTruth(*w.window, drive, options);
  return w;
}

CircleWindow circleWindow(const BaOptions& ba, double duration_s, double pixel_offset_px = 0.0) {
  const test::CircleDrive drive;
  CircleWindow w = startedWindow(ba);
  const std::vector<ImuSample> imu = drive.imu(duration_s + 0.5);
  const std::vector<WheelSample> wheels = drive.wheels(duration_s + 0.5);
  w.window->addObservations(undistorted(drive.frame(0.0), *drive.camera));
  for (int k = 1; k * 0.3 <= duration_s + 1e-9; ++k) {
    const double t = k * 0.3;
    w.window->addKeyframe(fromSeconds(t), imu, wheels);
    std::vector<std::pair<std::int64_t, Vec2>> observations = undistorted(drive.frame(t), *drive.camera);
    // One observation of the newest keyframe off by pixel_offset_px (normalized: / focal length).
    if (!observations.empty()) observations.front().second.x() += pixel_offset_px / drive.camera->intrinsics().fx;
    w.window->addObservations(observations);
    w.window->newest().speed_bias[0] += 0.05;
    w.last = w.window->solve();
    // The next IMU and odometry factors start at biases and an xi off the
    // truth, which the next solve pulls back: their linearization points are
    // then that far off (gyro bias 0.01 rad/s, accel bias 0.05 m/s^2, alpha_l 0.01).
    WindowKeyframe& kf = w.window->newest();
    kf.speed_bias[3] += 0.01;
    kf.speed_bias[6] += 0.05;
    kf.xi[XiIndex::alpha_l] += 0.01;
  }
  return w;
}

// rho(s) of each term's loss whose factor is a `Factor` (s: squared whitened residual); -1: no loss.
template <class Factor>
std::vector<double> lossesOf(const SlidingWindow& window, double s) {
  std::vector<double> out;
  for (const ResidualTerm& t : window.terms()) {
    // A reprojection between capture poses (t_d estimated) wraps the factor.
    const auto* capture = dynamic_cast<const CaptureTimeReprojection*>(t.cost);
    if (!dynamic_cast<const Factor*>(capture ? &capture->inner() : t.cost)) continue;
    double rho[3];
    if (t.loss) t.loss->Evaluate(s, rho);
    out.push_back(t.loss ? rho[0] : -1.0);
  }
  return out;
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
  window.setMeasuredSpeedDensity(0.0);  // noiseless wheels, as BaEstimator's wheel-noise meter measures them
  const double duration = 6.0, dt_kf = 0.3;
  const std::vector<ImuSample> imu = drive.imu(duration + 0.5);
  const std::vector<WheelSample> wheels = drive.wheels(duration + 0.5);

  startAtTruth(window, drive, options);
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

TEST_CASE("BA estimator: the same data give the same estimates to the bit, wherever the heap puts the window",
          "[ba][estimator][determinism]") {
  // Ceres orders the blocks of an elimination group by address. The window
  // once handed it its blocks as the heap placed them, and the same run gave
  // ATE 3.5 m, 5.4 m or 12.5 m as the output path's length or a thread next
  // to it moved the heap (a drawn paper-loop robot, seed 405).
  const test::CircleDrive drive;
  const EstimatorOptions options = circleOptions(drive);
  const double duration = 6.0;
  const std::vector<ImuSample> imu = drive.imu(duration);
  std::vector<WheelSample> wheels = drive.wheels(duration);
  // Some wheel noise, so that no solve lands exactly on the truth.
  std::mt19937 noise_rng(7);
  std::normal_distribution<double> noise(0.0, 0.02);
  for (WheelSample& w : wheels) {
    w.v_left += noise(noise_rng);
    w.v_right += noise(noise_rng);
  }
  // Allocations through volatile pointers, so that the compiler keeps them.
  void* (*volatile allocate)(std::size_t) = std::malloc;
  void (*volatile release)(void*) = std::free;
  auto run = [&](int holes) {
    // Holes of many sizes in the heap, every other block kept: the window's
    // objects land elsewhere, and in another order of addresses.
    std::vector<void*> kept;
    std::mt19937 rng(static_cast<unsigned>(holes));
    for (int i = 0; i < holes; ++i) {
      void* p = allocate(16 + rng() % 4096);
      if (i % 2 == 0) {
        kept.push_back(p);
      } else {
        release(p);
      }
    }
    BaEstimator estimator(options, BaOptions{}, circleCalibration(drive));
    feed(estimator, drive, imu, wheels, duration);
    std::vector<KeyframeEstimate> estimates = estimator.takeEstimates();
    for (void* p : kept) release(p);
    return estimates;
  };
  const std::vector<KeyframeEstimate> reference = run(0);
  REQUIRE(reference.size() > 15);
  for (int holes : {301, 2001, 8001}) {
    const std::vector<KeyframeEstimate> other = run(holes);
    REQUIRE(other.size() == reference.size());
    int differing = 0;
    double largest_m = 0.0;
    for (std::size_t i = 0; i < other.size(); ++i) {
      const bool same = other[i].T_G_O.p == reference[i].T_G_O.p && other[i].xi == reference[i].xi;
      differing += same ? 0 : 1;
      largest_m = std::max(largest_m, (other[i].T_G_O.p - reference[i].T_G_O.p).norm());
    }
    INFO(holes << " holes: " << differing << " of " << other.size() << " keyframes differ, by up to " << largest_m
               << " m");
    CHECK(differing == 0);
  }
}

TEST_CASE("BA estimator on a parked robot: no drift, a keyframe per still_keyframe_interval_s", "[ba][estimator][parked]") {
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
  auto run = [&](double still_keyframe_interval_s, std::size_t min_keyframes, std::size_t max_keyframes,
                 double max_bias_error) {
    BaOptions ba;
    ba.still_keyframe_interval_s = still_keyframe_interval_s;
    BaEstimator estimator(options, ba, circleCalibration(drive));
    feed(estimator, drive, imu, wheels, duration);
    const std::vector<KeyframeEstimate> estimates = estimator.takeEstimates();
    REQUIRE(!estimates.empty());
    const KeyframeEstimate& last = estimates.back();
    INFO("interval " << still_keyframe_interval_s << " s: keyframes " << estimates.size() << ", last at "
                     << toSeconds(last.t_ns) << " s: position " << last.T_G_O.p.transpose() << ", velocity "
                     << last.v_G_I.transpose() << ", gyro bias error " << (last.b_g - b_g).norm());
    CHECK(estimates.size() >= min_keyframes);
    CHECK(estimates.size() <= max_keyframes);
    CHECK(estimator.counters().zero_velocity_updates >= static_cast<long>(estimates.size()) - 2);
    CHECK(toSeconds(last.t_ns) > 60.0);
    CHECK(last.T_G_O.p.norm() < 0.005);
    CHECK(last.v_G_I.norm() < 0.005);
    CHECK((last.b_g - b_g).norm() < max_bias_error);
  };
  // The first keyframe, the one at the stop, one per 30 s parked.
  run(30.0, 2, 4, 1e-3);
  // The default: one per 0.5 s, each with its zero-velocity factor.
  run(0.5, 120, 135, 1e-4);  // 30 s: 1.4e-4 rad/s off, 0.5 s: 5.7e-5
}

TEST_CASE("ba loss keys: each factor's robust loss and its scale", "[ba][config][keys]") {
  const double s = 100.0;  // a residual of 10 sigmas
  auto huber = [](double a, double s) { return 2.0 * a * std::sqrt(s) - a * a; };
  auto cauchy = [](double a, double s) { return a * a * std::log1p(s / (a * a)); };
  // Reprojections of the held-bearing landmarks (the loss is the same with ba.landmark_bearing).
  const CircleWindow base = circleWindow(baWith({"ba.landmark_bearing=false"}), 1.8);
  REQUIRE(lossesOf<ReprojectionFactor>(*base.window, s).size() > 20);
  const CircleWindow bearing = circleWindow(baWith({}), 1.8);
  REQUIRE(lossesOf<BearingReprojectionFactor>(*bearing.window, s).size() > 20);
  for (double rho : lossesOf<BearingReprojectionFactor>(*bearing.window, s)) CHECK(rho == Approx(huber(1.0, s)));
  REQUIRE(!lossesOf<XiRandomWalkFactor>(*base.window, s).empty());
  for (double rho : lossesOf<ReprojectionFactor>(*base.window, s)) CHECK(rho == Approx(huber(1.0, s)));  // 1 px at 1 px noise
  for (double rho : lossesOf<OdometryFactor>(*base.window, s)) CHECK(rho == Approx(huber(3.0, s)));  // beside the gate
  for (double rho : lossesOf<XiRandomWalkFactor>(*base.window, s)) CHECK(rho == Approx(huber(3.0, s)));
  REQUIRE(!lossesOf<OdometryFactor>(*base.window, s).empty());
  const CircleWindow other = circleWindow(baWith({"ba.landmark_bearing=false", "ba.reprojection_loss=cauchy", "ba.reprojection_loss_px=2",
                                                  "ba.odometry_loss=huber", "ba.odometry_loss_sigma=4", "ba.xi_walk_loss=cauchy",
                                                  "ba.xi_walk_loss_sigma=5"}),
                                          1.8);
  const std::vector<double> reprojection = lossesOf<ReprojectionFactor>(*other.window, s);
  REQUIRE(!reprojection.empty());
  for (double rho : reprojection) CHECK(rho == Approx(cauchy(2.0, s)));
  for (double rho : lossesOf<OdometryFactor>(*other.window, s)) CHECK(rho == Approx(huber(4.0, s)));
  for (double rho : lossesOf<XiRandomWalkFactor>(*other.window, s)) CHECK(rho == Approx(cauchy(5.0, s)));
  const CircleWindow odometry = circleWindow(baWith({"ba.odometry_loss=cauchy", "ba.odometry_loss_sigma=2"}), 1.8);
  for (double rho : lossesOf<OdometryFactor>(*odometry.window, s)) CHECK(rho == Approx(cauchy(2.0, s)));
}

TEST_CASE("ba window keys: landmarks, bearing, outliers, iterations, re-linearization, odometry floor",
          "[ba][config][keys]") {
  const CircleWindow base = circleWindow(baWith({}), 1.8);
  REQUIRE(base.window->landmarkCount() > 20);
  // min_observations: a track needs that many keyframes before it is a landmark (4 keyframes by 0.9 s).
  CHECK(circleWindow(baWith({}), 0.9).window->landmarkCount() > 3);
  CHECK(circleWindow(baWith({"ba.min_observations=5"}), 0.9).window->landmarkCount() == 0);
  // landmark_bearing: each landmark's host observation becomes a factor of its own.
  // (on by default; off, the bearing is held at the host's observation and no such factor exists).
  CHECK(lossesOf<HostBearingFactor>(*base.window, 1.0).size() == base.window->landmarkCount());
  const CircleWindow held = circleWindow(baWith({"ba.landmark_bearing=false"}), 1.8);
  REQUIRE(held.window->landmarkCount() > 20);
  CHECK(lossesOf<HostBearingFactor>(*held.window, 1.0).empty());
  // max_reprojection_error_px: an observation 3 px off is kept at 4 px, removed at 1 px.
  // (held bearing: with the bearing estimated, no error was above 1 px after this solve.)
  CHECK(circleWindow(baWith({"ba.landmark_bearing=false"}), 1.8, 3.0).last.outliers_removed == 0);
  CHECK(circleWindow(baWith({"ba.landmark_bearing=false", "ba.max_reprojection_error_px=1"}), 1.8, 3.0)
            .last.outliers_removed >= 1);
  // max_iterations: the solve from the perturbed start stops there (Ceres counts the start as one more).
  REQUIRE(base.last.iterations > 2);
  CHECK(circleWindow(baWith({"ba.max_iterations=1"}), 1.8).last.iterations == 2);
  // relinearize_*: factors re-preintegrated once their linearization point moved this far.
  auto relinearized = [](const std::vector<std::string>& thresholds) {
    return circleWindow(baWith(thresholds), 1.8).last.relinearized;
  };
  const std::string gyro = "ba.relinearize_gyro_bias=0.02", accel = "ba.relinearize_accel_bias=0.1",
                    xi = "ba.relinearize_xi=0.02";
  CHECK(relinearized({}) == 2);  // the IMU and the odometry factor into the newest keyframe
  CHECK(relinearized({gyro, accel, xi}) == 0);
  CHECK(relinearized({accel, xi}) == 1);  // the gyro bias alone trips the IMU factor
  CHECK(relinearized({gyro, xi}) == 1);   // the accel bias alone
  CHECK(relinearized({gyro, accel}) == 1);  // xi alone trips the odometry factor
  // odometry_floor_sigma: a floor on the odometry factor's sigma; larger, the newest pose is less certain.
  Mat6 P_base, P_floor;
  Mat5 P_xi;
  base.window->newestCovariance(&P_base, &P_xi);
  circleWindow(baWith({"ba.odometry_floor_sigma=0.05"}), 1.8).window->newestCovariance(&P_floor, &P_xi);
  CHECK(P_floor.trace() > 1.2 * P_base.trace());
}

TEST_CASE("ba estimator keys: window_keyframes is the window, covariance the sigmas", "[ba][config][keys]") {
  const test::CircleDrive drive;
  auto run = [&](const std::vector<std::string>& overrides) {
    BaEstimator estimator(circleOptions(drive), baWith(overrides), circleCalibration(drive));
    const double duration = 3.0;
    feed(estimator, drive, drive.imu(duration), drive.wheels(duration), duration);
    return estimator.takeEstimates();
  };
  auto largestWindow = [](const std::vector<KeyframeEstimate>& estimates) {
    int n = 0;
    for (const KeyframeEstimate& e : estimates) n = std::max(n, e.num_clones);
    return n;
  };
  const std::vector<KeyframeEstimate> base = run({});
  REQUIRE(base.size() > 8);
  CHECK(largestWindow(base) == std::min<int>(15, static_cast<int>(base.size())));
  CHECK(base.back().xi_sigma.minCoeff() > 0.0);
  const std::vector<KeyframeEstimate> small = run({"ba.window_keyframes=4", "ba.covariance=false"});
  CHECK(largestWindow(small) == 4);
  CHECK(small.back().xi_sigma.isZero());
  CHECK(small.back().P_O.isZero());
  // (sparse_schur chooses Ceres's linear solver, the same solution either way;
  // prior_fej: test/ba/marginalization_test.cpp, "FEJ point kept".)
}

TEST_CASE("ba window: the odometry factor's common-mode compensation term follows the key and the measured noise",
          "[ba][window][odometry]") {
  const test::CircleDrive drive;
  auto compensation = [&](bool enabled, std::optional<double> measured_density) {
    EstimatorOptions options = circleOptions(drive);
    options.odometry.common_mode_bias_compensation = enabled;
    const ImuPropagator propagator(options.propagation);
    SlidingWindow window(windowOptions(options, BaOptions(), circleCalibration(drive), 0.1), propagator, drive.T_I_O,
                         drive.T_I_C);
    if (measured_density) window.setMeasuredSpeedDensity(*measured_density);
    startAtTruth(window, drive, options);
    window.addKeyframe(fromSeconds(0.3), drive.imu(1.0), drive.wheels(1.0));
    const LinearCostTerm* term = window.newest().odometry_compensation.get();
    return term ? term->gradient().norm() : 0.0;
  };
  const double configured = compensation(true, std::nullopt);
  CHECK(configured > 0.0);
  CHECK(compensation(false, std::nullopt) == 0.0);
  CHECK(compensation(true, 0.0) == 0.0);
  // The variance goes with the density squared: half the density, a quarter of the term.
  const double half = compensation(true, 0.5 * OdometryNoise().speed_density);
  CHECK(half == Approx(0.25 * configured).epsilon(1e-6));
}

TEST_CASE("ba window: the factors on the prior's keyframe take its pose and speed-bias at their first estimates",
          "[ba][window][fej]") {
  // The global yaw moves the velocities with the poses (e_z x v): an IMU factor
  // with the prior's pose at its first estimate and its velocity at the
  // current value gained yaw information.
  const test::CircleDrive drive;
  BaOptions ba;
  ba.window_keyframes = 3;
  const CircleWindow w = startedWindow(ba);
  SlidingWindow& window = *w.window;
  const std::vector<ImuSample> imu = drive.imu(3.0);
  const std::vector<WheelSample> wheels = drive.wheels(3.0);
  for (int k = 1; k <= 5; ++k) {
    window.addKeyframe(fromSeconds(0.3 * k), imu, wheels);
    window.solve();
    if (static_cast<int>(window.size()) > ba.window_keyframes) window.marginalizeOldest();
  }
  REQUIRE(window.prior() != nullptr);
  WindowKeyframe& oldest = const_cast<WindowKeyframe&>(window.keyframe(0));
  REQUIRE(window.prior()->linearizationPointOf(oldest.speed_bias) != nullptr);
  // The IMU factor from the oldest keyframe: its residual and its Jacobian on
  // the oldest pose (skew(R_i^T u), u with the oldest's velocity).
  auto evaluate = [&](Eigen::Matrix<double, 15, 7, Eigen::RowMajor>* J_pose, Vec15* r) {
    for (const ResidualTerm& t : window.terms()) {
      if (t.blocks.size() != 4 || t.blocks[0].x != oldest.pose || t.blocks[2].x != window.keyframe(1).pose) continue;
      std::vector<const double*> params;
      for (const ParameterBlock& b : t.blocks) params.push_back(b.x);
      double* jacobians[4] = {J_pose->data(), nullptr, nullptr, nullptr};
      return t.cost->Evaluate(params.data(), r->data(), jacobians);
    }
    return false;
  };
  Eigen::Matrix<double, 15, 7, Eigen::RowMajor> J_before, J_after;
  Vec15 r_before, r_after;
  REQUIRE(evaluate(&J_before, &r_before));
  oldest.speed_bias[SpeedBias::kVel] += 0.2;  // the oldest's velocity moves from its first estimate
  REQUIRE(evaluate(&J_after, &r_after));
  CHECK((r_after - r_before).norm() > 1e-3);     // the residual at the current values
  CHECK((J_after - J_before).norm() < 1e-12);  // the Jacobians at the first estimates
}

TEST_CASE("BA estimator: ba.odometry_gate takes a slip's odometry factor out and undoes its solve",
          "[ba][estimator][gate]") {
  const test::CircleDrive drive;
  const EstimatorOptions options = circleOptions(drive);
  const double duration = 8.0;
  const std::vector<ImuSample> imu = drive.imu(duration);
  std::vector<WheelSample> wheels = drive.wheels(duration);
  // A slip: for 0.1 s the left wheel turns twice as fast as than the ground moves it.
  for (WheelSample& w : wheels)
    if (w.t_ns >= fromSeconds(4.0) && w.t_ns < fromSeconds(4.1)) w.v_left *= 2.0;
  auto run = [&](bool gate) {
    const BaOptions ba = baWith({gate ? "ba.odometry_gate=true" : "ba.odometry_gate=false"});
    BaEstimator estimator(options, ba, circleCalibration(drive));
    feed(estimator, drive, imu, wheels, duration);
    const std::vector<KeyframeEstimate> estimates = estimator.takeEstimates();
    REQUIRE(!estimator.events().empty());
    const Pose T_Gtruth_G = drive.T_G_O(toSeconds(estimator.events().front().t_ns));
    double worst = 0.0;
    for (const KeyframeEstimate& e : estimates)
      worst = std::max(worst, (e.T_G_O.p - (T_Gtruth_G.inverse() * drive.T_G_O(toSeconds(e.t_ns))).p).norm());
    const EstimatorCounters& c = estimator.counters();
    INFO("gate " << gate << ": worst position error " << worst << " m; odometry " << c.odometry_applied
                 << " applied, " << c.odometry_gated_out << " beyond the gate, " << c.xi_releases << " xi releases, "
                 << estimates.size() << " keyframes");
    CHECK(c.odometry_gated_out > 0);
    // Every keyframe after the first has its interval's factor, but the slip's with the gate.
    CHECK(c.odometry_applied == static_cast<long>(estimates.size()) - (gate ? 2 : 1));
    int rejection_events = 0;
    for (const HealthEvent& e : estimator.events()) rejection_events += e.what.find("rejected by the gate") != std::string::npos;
    CHECK(rejection_events == (gate ? 1 : 0));
    return worst;
  };
  const double worst_off = run(false);
  const double worst_on = run(true);
  INFO("worst position error: " << worst_off << " m without the gate, " << worst_on << " m with it");
  CHECK(worst_on < 0.1 * worst_off);
}

TEST_CASE("ba window: the newest odometry interval's gate statistic is the one before it was added (S = I + J C J^T)",
          "[ba][window][gate]") {
  // The statistic is computed from the solved window with the factor in it;
  // here it is checked against the brute force: the window solved without
  // the factor, its residual there, and the covariance C of its blocks then.
  const test::CircleDrive drive;
  CircleWindow w = startedWindow(BaOptions());
  SlidingWindow& window = *w.window;
  const std::vector<ImuSample> imu = drive.imu(3.0);
  std::vector<WheelSample> wheels = drive.wheels(3.0);
  // The last interval (2.1-2.4 s): the left wheel 15 % fast, far beyond the gate.
  for (WheelSample& s : wheels)
    if (s.t_ns > fromSeconds(2.1)) s.v_left *= 1.15;
  for (int k = 1; k <= 8; ++k) {
    window.addKeyframe(fromSeconds(0.3 * k), imu, wheels);
    window.addObservations(undistorted(drive.frame(0.3 * k), *drive.camera));
    window.solve();
  }
  const std::optional<double> d2 = window.newestOdometryMahalanobis();
  REQUIRE(d2);

  window.rejectNewestOdometry();
  window.solve();
  WindowKeyframe& prev = const_cast<WindowKeyframe&>(window.keyframe(window.size() - 2));
  WindowKeyframe& kf = window.newest();
  const MatX C = marginalCovariance(window.terms(), {prev.pose, prev.xi, kf.pose});
  REQUIRE(window.restoreRejectedOdometry(1) == 1);
  const PoseManifold pose_manifold;
  const ResidualTerm term{kf.odometry.get(),
                          nullptr,
                          {{prev.pose, kPoseParamSize, &pose_manifold}, {prev.xi, kXiSize}, {kf.pose, kPoseParamSize, &pose_manifold}}};
  std::vector<MatX> J_blocks;
  const VecX r = evaluateTangent(term, &J_blocks);
  MatX J(6, 17);
  J << J_blocks[0], J_blocks[1], J_blocks[2];
  const MatX S = MatX::Identity(6, 6) + J * C * J.transpose();
  const double d2_brute = r.dot(S.ldlt().solve(r));
  INFO("from the solved window " << *d2 << ", brute force " << d2_brute);
  CHECK(d2_brute > 20.0);
  CHECK(*d2 == Approx(d2_brute).epsilon(0.1));
}
