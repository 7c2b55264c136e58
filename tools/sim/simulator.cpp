#include "tools/sim/simulator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "core/camera_model.h"
#include "core/error.h"
#include "core/tum_file.h"
#include "tools/sim/path.h"
#include "tools/sim/robot_motion.h"
#include "tools/sim/wheel_smoothing.h"

namespace skidvio::sim {

namespace {

/// Sample times k * 1e9 / rate_hz, rounded to ns.
struct SampleClock {
  double rate_hz;
  std::int64_t k = 0;
  TimeNs next() const { return static_cast<TimeNs>(std::llround(static_cast<double>(k) * 1e9 / rate_hz)); }
};

Path loadFollowPath(const std::string& file) {
  TumReader reader(file);
  std::vector<Vec2> xy;
  for (const StampedPose& p : reader.readAll()) xy.emplace_back(p.T.p.x(), p.T.p.y());
  try {
    return pathFromTrajectory(xy);
  } catch (const std::invalid_argument& e) {
    throw InputError(file, e.what());
  }
}

}  // namespace

SimulatedData simulate(const RobotConfig& robot, const SimulatorOptions& options_in, std::uint64_t seed,
                       const ProgressCallback& progress) {
  SimulatorOptions o = options_in;
  std::mt19937_64 master(seed);
  const std::uint64_t terrain_seed = master(), path_seed = master(), xi_seed = master(), imu_seed = master(),
                      wheel_seed = master(), gps_seed = master(), world_seed = master(), camera_seed = master();
  const std::uint64_t render_seed = master();  // after the others: adding it changed none of them

  // Paths.
  Path loop_path, follow_path;
  if (o.loop_length_m > 0.0) {
    std::mt19937_64 rng(path_seed);
    loop_path = makeLoopPath(o.loop_length_m, o.loop_wiggle_m, rng);
  }
  if (!o.path_file.empty()) follow_path = loadFollowPath(o.path_file);
  std::vector<Maneuver> script;
  script.push_back({});
  script.back().kind = ManeuverKind::kStop;
  script.back().duration_s = std::max(o.start_still_s, 1e-3);
  if (!o.script.empty()) {
    for (const Maneuver& m : parseScript(o.script)) {
      if (m.kind == ManeuverKind::kLoop && loop_path.points.empty())
        throw std::invalid_argument("the script drives a loop but loop_length_m is 0");
      if (m.kind == ManeuverKind::kFollow && follow_path.points.empty())
        throw std::invalid_argument("the script follows a path but path_file is empty");
      script.push_back(m);
    }
  }
  if (o.end_still_s > 0.0) {
    script.push_back({});
    script.back().kind = ManeuverKind::kStop;
    script.back().duration_s = o.end_still_s;
  }

  // Terrain area and terrain types.
  if (o.terrain.half_extent_m <= 0.0) {
    const Path& p = loop_path.points.empty() ? follow_path : loop_path;
    if (p.points.empty()) {
      o.terrain.half_extent_m = 60.0;
    } else {
      Vec2 lo = p.points.front(), hi = lo;
      for (const Vec2& q : p.points) {
        lo = lo.cwiseMin(q);
        hi = hi.cwiseMax(q);
      }
      o.terrain.center = 0.5 * (lo + hi);
      o.terrain.half_extent_m = 0.5 * (hi - lo).maxCoeff() + 20.0;
    }
  }
  std::mt19937_64 terrain_rng(terrain_seed);
  const auto terrain_ptr = std::make_shared<const Terrain>(o.terrain, terrain_rng);
  const Terrain& terrain = *terrain_ptr;
  std::vector<TerrainSeed> seeds = o.terrain_map.seeds;
  if (!o.terrain_map.along_loop.empty() && !loop_path.points.empty()) {
    std::istringstream words(o.terrain_map.along_loop);
    std::vector<TerrainType> types;
    std::string w;
    while (words >> w)
      for (const auto& e : terrainTypeNames())
        if (e.first == w) types.push_back(e.second);
    for (std::size_t i = 0; i < types.size(); ++i) {
      const Vec2 p = loop_path.at(loop_path.length() * (static_cast<double>(i) + 0.5) / types.size());
      seeds.push_back({p.x(), p.y(), types[i]});
    }
  }
  const auto map_ptr = std::make_shared<const TerrainMap>(seeds, o.terrain_map.default_type);
  const TerrainMap& map = *map_ptr;

  // Motion.
  TrueXi xi(o.xi, o.slip, map.typeAt(0.0, 0.0), xi_seed);
  WheelCommand command(o.motion.knot_period_s);
  const RobotMotion motion(terrain, xi, command);
  DriverOptions driver_options = o.driver;
  driver_options.max_angular_acc = o.motion.max_angular_acc;
  driver_options.max_linear_acc = o.motion.max_linear_acc;
  Driver driver(script, driver_options, loop_path, follow_path);

  // Sensors.
  const Pose T_O_I = robot.T_I_O.inverse();
  const Pose T_O_C = T_O_I * robot.camera.T_I_C;
  const Vec3 g_G(0.0, 0.0, -robot.imu.gravity_magnitude);
  const bool noise = o.sensors.noise;
  std::mt19937_64 imu_rng(imu_seed), wheel_rng(wheel_seed), gps_rng(gps_seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  // The draws in named steps: the order of a call's arguments is unspecified
  // (g++ takes them right to left on x86-64, left to right on aarch64), and
  // the same seed must give the same bytes everywhere. This is x86-64's order.
  auto gauss3 = [&](std::mt19937_64& r) {
    const double z = n01(r), y = n01(r), x = n01(r);
    return Vec3(x, y, z);
  };
  const double imu_dt = 1.0 / robot.imu.rate_hz;
  const double sigma_g = robot.imu.gyroscope_noise_density / std::sqrt(imu_dt);
  const double sigma_a = robot.imu.accelerometer_noise_density / std::sqrt(imu_dt);
  const double sigma_bg = robot.imu.gyroscope_random_walk * std::sqrt(imu_dt);
  const double sigma_ba = robot.imu.accelerometer_random_walk * std::sqrt(imu_dt);
  const double sigma_wheel = robot.wheels.speedSigmaPerSample();
  // Controller odometry: the wheel stream is a moving average of the true speeds, fed every integration step.
  std::optional<CausalMovingAverage> wheel_smoother;
  if (o.sensors.wheel_smoothing_s > 0.0) wheel_smoother.emplace(o.sensors.wheel_smoothing_s);
  const auto feedWheelSmoother = [&](TimeNs t_ns) {
    if (!wheel_smoother) return;
    double o_l = 0.0, o_r = 0.0;
    command.eval(toSeconds(t_ns), o_l, o_r);
    wheel_smoother->push(t_ns, Vec2(o_l, o_r));
  };
  Vec3 b_g = noise ? o.sensors.initial_gyro_bias : Vec3::Zero();
  Vec3 b_a = noise ? o.sensors.initial_accel_bias : Vec3::Zero();

  SampleClock imu_clock{robot.imu.rate_hz}, wheel_clock{robot.wheels.rate_hz},
      gt_clock{o.sensors.groundtruth_rate_hz > 0 ? o.sensors.groundtruth_rate_hz : robot.imu.rate_hz},
      xi_clock{o.sensors.xi_truth_rate_hz > 0 ? o.sensors.xi_truth_rate_hz : robot.wheels.rate_hz},
      gps_clock{o.sensors.gps_rate_hz}, cam_clock{robot.camera.rate_hz}, knot_clock{1.0 / o.motion.knot_period_s};
  SampleClock* clocks[] = {&imu_clock, &wheel_clock, &gt_clock, &xi_clock, &gps_clock, &cam_clock, &knot_clock};

  SimulatedData out;
  SimulationSummary& summary = out.summary;
  std::vector<TimeNs> cam_times;
  PlanarState state;
  TimeNs t_cur = 0;
  TimeNs end_ns = o.max_duration_s > 0.0 ? fromSeconds(o.max_duration_s) : std::numeric_limits<TimeNs>::max();
  const TimeNs step_ns = std::max<TimeNs>(1000, fromSeconds(o.motion.integration_step_s));
  Vec2 desired(0.0, 0.0);  // [v, w] of the last knot
  std::vector<TerrainType> visited = {map.typeAt(0.0, 0.0)};
  double last_progress = 0.0;
  feedWheelSmoother(t_cur);

  while (true) {
    TimeNs t = std::numeric_limits<TimeNs>::max();
    for (const SampleClock* c : clocks) t = std::min(t, c->next());
    if (t > end_ns) break;
    while (t_cur < t) {
      const TimeNs h = std::min(step_ns, t - t_cur);
      xi.extendTo(toSeconds(t_cur) + 10.0);
      const PlanarState before = state;
      state = motion.step(state, toSeconds(t_cur), toSeconds(h));
      t_cur += h;
      feedWheelSmoother(t_cur);
      const TerrainType here = map.typeAt(state.x, state.y);
      xi.setTerrain(here, toSeconds(t_cur));
      if (std::find(visited.begin(), visited.end(), here) == visited.end()) visited.push_back(here);
      summary.distance_m += std::hypot(state.x - before.x, state.y - before.y);
    }
    const double ts = toSeconds(t);
    if (progress && ts - last_progress >= 10.0) {
      last_progress = ts;
      progress(ts);
    }
    if (knot_clock.next() == t) {
      ++knot_clock.k;
      DriverInput in;
      in.t = ts;
      in.p = Vec2(state.x, state.y);
      in.yaw = motion.horizontalYaw(state);
      in.speed = desired.x();
      const DriveTarget target = driver.update(in);
      if (target.finished) end_ns = std::min(end_ns, t);
      // Acceleration limits on the body speeds, then the nominal inverse ICR
      // model of the terrain under the robot (a well-tuned controller: it knows
      // the robot's alpha_scale, so a drawn robot drives the same path).
      const double dv_max = o.motion.max_linear_acc * o.motion.knot_period_s;
      const double dw_max = o.motion.max_angular_acc * o.motion.knot_period_s;
      desired.x() += std::clamp(target.v - desired.x(), -dv_max, dv_max);
      desired.y() += std::clamp(target.w - desired.y(), -dw_max, dw_max);
      const Xi nom = nominalXi(map.typeAt(state.x, state.y), o.xi.alpha_scale);
      Vec2 wheels((desired.x() - nom(XiIndex::Y_l) * desired.y()) / nom(XiIndex::alpha_l),
                  (desired.x() - nom(XiIndex::Y_r) * desired.y()) / nom(XiIndex::alpha_r));
      const double peak = wheels.cwiseAbs().maxCoeff();
      if (peak > o.motion.max_wheel_speed) wheels *= o.motion.max_wheel_speed / peak;
      if (target.finished) wheels.setZero();
      command.push(wheels);
    }
    const bool want_kin = imu_clock.next() == t || wheel_clock.next() == t || gt_clock.next() == t ||
                          xi_clock.next() == t || gps_clock.next() == t || cam_clock.next() == t;
    if (!want_kin) continue;
    const TrueKinematics kin = motion.kinematics(state, ts);
    if (imu_clock.next() == t) {
      ++imu_clock.k;
      ImuTruth truth;
      truth.t_ns = t;
      const Mat3 R_G_I = kin.T_G_O.R * T_O_I.R;
      const Vec3 a_G_I = kin.a_G_O + kin.ddR_G_O * T_O_I.p;
      truth.w_I = robot.T_I_O.R * kin.w_O;
      truth.a_I = R_G_I.transpose() * (a_G_I - g_G);
      truth.v_G_I = kin.v_G_O + kin.dR_G_O * T_O_I.p;
      truth.b_g = b_g;
      truth.b_a = b_a;
      ImuSample s;
      s.t_ns = t;
      s.w_m = truth.w_I + b_g;
      s.a_m = truth.a_I + b_a;
      if (noise) {
        s.w_m += sigma_g * gauss3(imu_rng);
        s.a_m += sigma_a * gauss3(imu_rng);
        b_g += sigma_bg * gauss3(imu_rng);
        b_a += sigma_ba * gauss3(imu_rng);
      }
      out.imu.push_back(s);
      out.imu_truth.push_back(truth);
    }
    if (wheel_clock.next() == t) {
      ++wheel_clock.k;
      WheelSample w{t, kin.o_l, kin.o_r};
      out.wheels_true.push_back(w);
      out.wheel_slip.push_back(xi.slipActive(ts));
      if (wheel_smoother) {
        const Vec2 smoothed = wheel_smoother->average();
        w.v_left = smoothed.x();
        w.v_right = smoothed.y();
      }
      if (noise) {
        w.v_left += sigma_wheel * n01(wheel_rng);
        w.v_right += sigma_wheel * n01(wheel_rng);
      }
      out.wheels.push_back(w);
    }
    if (gt_clock.next() == t) {
      ++gt_clock.k;
      out.groundtruth.push_back({t, kin.T_G_O});
      summary.max_slope_rad = std::max(summary.max_slope_rad, terrain.slope(state.x, state.y));
    }
    if (xi_clock.next() == t) {
      ++xi_clock.k;
      StampedXi sx;
      sx.t_ns = t;
      sx.xi = kin.xi;
      out.xi_truth.push_back(sx);
    }
    if (gps_clock.next() == t) {
      ++gps_clock.k;
      GpsSample g{t, kin.T_G_O.p};
      if (noise) g.p_G += o.sensors.gps_noise_m * gauss3(gps_rng);
      out.gps.push_back(g);
    }
    if (cam_clock.next() == t) {
      ++cam_clock.k;
      cam_times.push_back(t);
      out.camera_poses.push_back(kin.T_G_O * T_O_C);
    }
  }
  summary.duration_s = toSeconds(t_cur);
  summary.slip_events = 0;
  for (std::size_t i = 1; i < out.wheel_slip.size(); ++i)
    if (out.wheel_slip[i] && !out.wheel_slip[i - 1]) ++summary.slip_events;
  for (TerrainType v : visited) summary.terrains.push_back(terrainTypeName(v));
  if (!out.groundtruth.empty()) {
    const Pose& a = out.groundtruth.front().T;
    const Pose& b = out.groundtruth.back().T;
    summary.end_position_error_m = (b.p - a.p).norm();
    summary.end_yaw_error_rad =
        std::abs(std::remainder(std::atan2(b.R(1, 0), b.R(0, 0)) - std::atan2(a.R(1, 0), a.R(0, 0)), 2 * M_PI));
  }

  // The world around the driven path, then the camera.
  if (progress) progress(-1.0);
  std::vector<Vec3> path_G;
  for (const Pose& T_G_C : out.camera_poses) path_G.push_back(T_G_C.p);
  std::mt19937_64 world_rng(world_seed);
  const auto world_ptr = std::make_shared<const LandmarkWorld>(o.world, terrain, path_G, world_rng);
  const LandmarkWorld& world = *world_ptr;
  const std::unique_ptr<CameraModel> camera = makeCamera(robot.camera.intrinsics);
  FeatureTrackSimulator tracker(o.camera, *camera, world, noise, robot.camera.pixel_noise_sigma, camera_seed);
  const TimeNs camera_clock_offset_ns = fromSeconds(o.sensors.camera_clock_offset_s);
  for (std::size_t i = 0; i < cam_times.size(); ++i) {
    std::vector<ObservationTruth> truth;
    out.frames.push_back(tracker.observe(cam_times[i], out.camera_poses[i], &truth));
    out.frames.back().t_ns -= camera_clock_offset_ns;  // the camera's own clock, after its true-time draws
    summary.observations += truth.size();
    out.frame_truth.push_back(std::move(truth));
  }
  // A camera whose clock lags starts a little later on its own clock: frames
  // that would be stamped before 0 were not recorded.
  std::size_t first = 0;
  while (first < out.frames.size() && out.frames[first].t_ns < 0) summary.observations -= out.frame_truth[first++].size();
  out.frames.erase(out.frames.begin(), out.frames.begin() + first);
  out.frame_truth.erase(out.frame_truth.begin(), out.frame_truth.begin() + first);
  out.camera_poses.erase(out.camera_poses.begin(), out.camera_poses.begin() + first);
  out.landmarks_G = world.landmarks();
  out.terrain = terrain_ptr;
  out.terrain_map = map_ptr;
  out.world = world_ptr;
  out.render_seed = render_seed;
  summary.landmarks = out.landmarks_G.size();
  summary.tracks = static_cast<std::size_t>(tracker.tracksStarted());
  return out;
}

}  // namespace skidvio::sim
