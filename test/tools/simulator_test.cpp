#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <sstream>
#include <string>

#include "core/camera_model.h"
#include "core/config_file.h"
#include "core/icr_model.h"
#include "core/so3.h"
#include "tools/sim/dataset_export.h"
#include "tools/sim/robot_motion.h"
#include "tools/sim/simulator.h"
#include "support/temp_dir.h"

using namespace skidvio;
using namespace skidvio::sim;

namespace {

RobotConfig simRobot() {
  return loadConfigFile(std::string(SKIDVIO_SOURCE_DIR) + "/config/sim_robot.yaml").robot;
}

/// The `short` scenario without noise: the data must then be exact.
SimulatorOptions noiseless(const std::string& scenario = "short") {
  SimulatorOptions o = builtinScenario(scenario);
  o.sensors.noise = false;
  return o;
}

/// Cubic (4-point Lagrange) value halfway between samples k and k+1.
template <class F>
Vec3 midpoint(const F& f, std::size_t k, std::size_t n) {
  if (k == 0 || k + 2 >= n) return Vec3(0.5 * (f(k) + f(k + 1)));
  return Vec3((-f(k - 1) + 9.0 * f(k) + 9.0 * f(k + 1) - f(k + 2)) / 16.0);
}

double yawOf(const Mat3& R) { return std::atan2(R(1, 0), R(0, 0)); }

}  // namespace

TEST_CASE("Taylor jets give exact derivatives of smooth formulas", "[sim]") {
  using J = Jet<3>;
  const double t0 = 0.7;
  const J t = J::variable(t0);
  const J f = exp(sin(t) * 2.0) / sqrt(t * t + 1.0);
  auto g = [](double x) { return std::exp(2.0 * std::sin(x)) / std::sqrt(x * x + 1.0); };
  const double h = 1e-3;
  CHECK(f.value() == Approx(g(t0)).epsilon(1e-14));
  CHECK(f.derivative(1) == Approx((g(t0 + h) - g(t0 - h)) / (2 * h)).epsilon(1e-6));
  CHECK(f.derivative(2) == Approx((g(t0 + h) - 2 * g(t0) + g(t0 - h)) / (h * h)).epsilon(1e-5));
  const double d3 = (g(t0 + 2 * h) - 2 * g(t0 + h) + 2 * g(t0 - h) - g(t0 - 2 * h)) / (2 * h * h * h);
  CHECK(f.derivative(3) == Approx(d3).epsilon(1e-4));
}

TEST_CASE("Robot motion follows the ICR model on tilted ground", "[sim]") {
  TerrainOptions to;
  to.max_slope_deg = 10.0;
  to.half_extent_m = 20.0;
  to.start_flat_radius_m = 0.0;
  to.start_flat_blend_m = 0.5;
  std::mt19937_64 rng(3);
  const Terrain terrain(to, rng);
  XiProcessOptions xo;
  SlipOptions so;
  so.enabled = false;
  TrueXi xi(xo, so, TerrainType::kLawn, 11);
  xi.extendTo(30.0);
  WheelCommand command(0.1);
  for (int k = 0; k < 100; ++k) command.push(Vec2(0.8 + 0.3 * std::sin(0.2 * k), 1.1 - 0.2 * std::cos(0.3 * k)));
  const RobotMotion motion(terrain, xi, command);
  PlanarState s{7.0, -4.0, 0.3};
  const double t = 2.34;
  const TrueKinematics k = motion.kinematics(s, t);
  // z axis on the surface normal, on the surface.
  CHECK((k.T_G_O.R.col(2) - terrain.normal(s.x, s.y)).norm() < 1e-12);
  CHECK(k.T_G_O.p.z() == Approx(terrain.height(s.x, s.y)).margin(1e-12));
  CHECK(std::abs(terrain.slope(s.x, s.y)) > 0.01);
  // Body velocity and yaw rate equal the ICR model with the true xi (core icrVelocity).
  const Vec3 v_O = k.T_G_O.R.transpose() * k.v_G_O;
  const Vec3 icr = icrVelocity(xi.xiValue(t), k.o_l, k.o_r);
  CHECK(v_O.x() == Approx(icr(0)).margin(1e-12));
  CHECK(v_O.y() == Approx(icr(1)).margin(1e-12));
  CHECK(std::abs(v_O.z()) < 1e-12);
  CHECK(k.w_O.z() == Approx(icr(2)).margin(1e-12));
  CHECK(std::abs(k.w_O.x()) + std::abs(k.w_O.y()) > 1e-4);  // the ground's curvature rolls the robot
  // Jet derivatives agree with differences of the RK4-integrated trajectory.
  const double h = 1e-3;  // differences are O(h^2) ~ 1e-7 accurate
  const PlanarState sp = motion.step(s, t, h);
  PlanarState sm = s;
  {  // step back: integrate from t - h with a few small steps by bisection-free shooting
    PlanarState guess = s;
    for (int it = 0; it < 5; ++it) {
      const PlanarState fwd = motion.step(guess, t - h, h);
      guess.x += s.x - fwd.x;
      guess.y += s.y - fwd.y;
      guess.psi += s.psi - fwd.psi;
    }
    sm = guess;
  }
  auto position = [&](const PlanarState& q) { return Vec3(q.x, q.y, terrain.height(q.x, q.y)); };
  const Vec3 v_num = (position(sp) - position(sm)) / (2 * h);
  const Vec3 a_num = (position(sp) - 2 * position(s) + position(sm)) / (h * h);
  CHECK((v_num - k.v_G_O).norm() < 1e-6);
  CHECK((a_num - k.a_G_O).norm() < 1e-6);
  const M3<double> Rp = motion.rotation(sp.x, sp.y, sp.psi), Rm = motion.rotation(sm.x, sm.y, sm.psi);
  const Mat3 dR_num = (toEigen(Rp) - toEigen(Rm)) / (2 * h);
  const Mat3 ddR_num = (toEigen(Rp) - 2 * k.T_G_O.R + toEigen(Rm)) / (h * h);
  CHECK((dR_num - k.dR_G_O).norm() < 1e-6);
  CHECK((ddR_num - k.ddR_G_O).norm() < 1e-6);
}

TEST_CASE("Noiseless IMU integrates to the ground truth over 60 s", "[sim]") {
  const RobotConfig robot = simRobot();
  const SimulatedData d = simulate(robot, noiseless(), 7);
  REQUIRE(d.summary.duration_s == Approx(60.0).margin(0.01));
  REQUIRE(d.groundtruth.size() == d.imu.size());
  REQUIRE(d.summary.distance_m > 25.0);
  REQUIRE(d.summary.max_slope_rad > 2.0 * M_PI / 180.0);
  const Pose T_O_I = robot.T_I_O.inverse();
  const Vec3 g(0, 0, -robot.imu.gravity_magnitude);
  // Exact initial state: at rest, pose from the ground truth.
  Quat q(d.groundtruth[0].T.R * T_O_I.R);
  Vec3 p = d.groundtruth[0].T * T_O_I.p;
  Vec3 v = Vec3::Zero();
  const std::size_t n = d.imu.size();
  auto w_at = [&](std::size_t k) { return d.imu[k].w_m; };
  auto a_at = [&](std::size_t k) { return d.imu[k].a_m; };
  double max_p_err = 0.0, max_r_err = 0.0;
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double h = toSeconds(d.imu[k + 1].t_ns - d.imu[k].t_ns);
    const Vec3 w[3] = {w_at(k), midpoint(w_at, k, n), w_at(k + 1)};
    const Vec3 a[3] = {a_at(k), midpoint(a_at, k, n), a_at(k + 1)};
    struct Y {
      Eigen::Vector4d q;
      Vec3 v, p;
    };
    auto f = [&](const Y& y, int i) {
      const Quat qq(y.q(0), y.q(1), y.q(2), y.q(3));
      const Quat dq = qq * Quat(0.0, w[i].x(), w[i].y(), w[i].z());
      Y r;
      r.q = 0.5 * Eigen::Vector4d(dq.w(), dq.x(), dq.y(), dq.z());
      r.v = qq.normalized().toRotationMatrix() * a[i] + g;
      r.p = y.v;
      return r;
    };
    auto add = [](const Y& y, const Y& k_, double s) { return Y{y.q + s * k_.q, y.v + s * k_.v, y.p + s * k_.p}; };
    const Y y0{Eigen::Vector4d(q.w(), q.x(), q.y(), q.z()), v, p};
    const Y k1 = f(y0, 0), k2 = f(add(y0, k1, h / 2), 1), k3 = f(add(y0, k2, h / 2), 1), k4 = f(add(y0, k3, h), 2);
    const Y y1{y0.q + h / 6 * (k1.q + 2 * k2.q + 2 * k3.q + k4.q), y0.v + h / 6 * (k1.v + 2 * k2.v + 2 * k3.v + k4.v),
               y0.p + h / 6 * (k1.p + 2 * k2.p + 2 * k3.p + k4.p)};
    q = Quat(y1.q(0), y1.q(1), y1.q(2), y1.q(3)).normalized();
    v = y1.v;
    p = y1.p;
    const Pose& T = d.groundtruth[k + 1].T;
    max_p_err = std::max(max_p_err, (p - T * T_O_I.p).norm());
    max_r_err = std::max(max_r_err, Log(Mat3((T.R * T_O_I.R).transpose() * q.toRotationMatrix())).norm());
  }
  INFO("max position error " << max_p_err << " m, max attitude error " << max_r_err << " rad");
  CHECK(max_p_err < 1e-3);
  CHECK(max_r_err < 1e-5);
  // The true velocity kept alongside agrees with the integration at the end.
  CHECK((v - d.imu_truth.back().v_G_I).norm() < 1e-3);
}

TEST_CASE("Noiseless wheels through the true xi reproduce the ground-truth motion", "[sim]") {
  const RobotConfig robot = simRobot();
  SECTION("flat ground: planar x, y and yaw") {
    SimulatorOptions o = noiseless();
    o.terrain.enabled = false;
    o.slip.enabled = false;
    const SimulatedData d = simulate(robot, o, 5);
    REQUIRE(d.xi_truth.size() == d.wheels.size());
    const std::size_t n = d.wheels.size();
    auto vel = [&](std::size_t k) {
      return icrVelocity(d.xi_truth[k].xi, d.wheels[k].v_left, d.wheels[k].v_right);
    };
    double x = 0, y = 0, yaw = 0, max_p = 0, max_yaw = 0;
    std::size_t gi = 0;
    for (std::size_t k = 0; k + 1 < n; ++k) {
      const double h = toSeconds(d.wheels[k + 1].t_ns - d.wheels[k].t_ns);
      const Vec3 u[3] = {vel(k), midpoint(vel, k, n), vel(k + 1)};
      auto f = [&](const Vec3& s, int i) {
        return Vec3(std::cos(s.z()) * u[i](0) - std::sin(s.z()) * u[i](1),
                    std::sin(s.z()) * u[i](0) + std::cos(s.z()) * u[i](1), u[i](2));
      };
      const Vec3 s0(x, y, yaw);
      const Vec3 k1 = f(s0, 0), k2 = f(s0 + h / 2 * k1, 1), k3 = f(s0 + h / 2 * k2, 1), k4 = f(s0 + h * k3, 2);
      const Vec3 s1 = s0 + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      x = s1.x();
      y = s1.y();
      yaw = s1.z();
      while (gi < d.groundtruth.size() && d.groundtruth[gi].t_ns < d.wheels[k + 1].t_ns) ++gi;
      REQUIRE(d.groundtruth[gi].t_ns == d.wheels[k + 1].t_ns);
      const Pose& T = d.groundtruth[gi].T;
      max_p = std::max(max_p, std::hypot(T.p.x() - x, T.p.y() - y));
      max_yaw = std::max(max_yaw, std::abs(std::remainder(yawOf(T.R) - yaw, 2 * M_PI)));
    }
    INFO("max planar error " << max_p << " m, yaw " << max_yaw << " rad");
    CHECK(max_p < 1e-3);
    CHECK(max_yaw < 1e-5);
  }
  SECTION("hilly ground: position along the true attitude") {
    SimulatorOptions o = noiseless();
    o.terrain.max_slope_deg = 10.0;
    o.slip.enabled = false;
    const SimulatedData d = simulate(robot, o, 5);
    // Ground truth at 200 Hz holds the wheel times and their midpoints.
    const std::size_t n = d.wheels.size();
    REQUIRE(d.groundtruth.size() >= 2 * n - 1);
    auto vel = [&](std::size_t k) {
      return icrVelocity(d.xi_truth[k].xi, d.wheels[k].v_left, d.wheels[k].v_right);
    };
    Vec3 p = d.groundtruth[0].T.p;
    double max_p = 0, max_wz = 0;
    for (std::size_t k = 0; k + 1 < n; ++k) {
      const double h = toSeconds(d.wheels[k + 1].t_ns - d.wheels[k].t_ns);
      const Pose& T0 = d.groundtruth[2 * k].T;
      const Pose& Tm = d.groundtruth[2 * k + 1].T;
      const Pose& T1 = d.groundtruth[2 * k + 2].T;
      REQUIRE(d.groundtruth[2 * k + 2].t_ns == d.wheels[k + 1].t_ns);
      const Vec3 u0 = vel(k), um = midpoint(vel, k, n), u1 = vel(k + 1);
      // Simpson on dp/dt = R_G_O [v_x, v_y, 0].
      p += h / 6 * (T0.R * Vec3(u0(0), u0(1), 0) + 4 * Tm.R * Vec3(um(0), um(1), 0) + T1.R * Vec3(u1(0), u1(1), 0));
      max_p = std::max(max_p, (p - T1.p).norm());
      // Yaw rate in the body: z of Log(R0^T R1) over the interval vs Simpson of w_z.
      const double dyaw = Log(Mat3(T0.R.transpose() * T1.R)).z();
      max_wz = std::max(max_wz, std::abs(dyaw - h / 6 * (u0(2) + 4 * um(2) + u1(2))));
    }
    INFO("max position error " << max_p << " m, max yaw-increment error " << max_wz << " rad");
    CHECK(max_p < 1e-3);
    CHECK(max_wz < 1e-5);
  }
}

TEST_CASE("Visible landmarks reproject to their noiseless pixels", "[sim]") {
  const RobotConfig robot = simRobot();
  SimulatorOptions o = builtinScenario("short");
  o.max_duration_s = 20.0;
  SECTION("noiseless: exact pixels from the ground-truth pose") {
    o.sensors.noise = false;
    const SimulatedData d = simulate(robot, o, 9);
    const auto camera = makeCamera(robot.camera.intrinsics);
    const Pose T_O_C = robot.T_I_O.inverse() * robot.camera.T_I_C;
    std::size_t checked = 0, gi = 0;
    REQUIRE(d.frames.size() == 201);
    for (std::size_t f = 0; f < d.frames.size(); ++f) {
      while (d.groundtruth[gi].t_ns < d.frames[f].t_ns) ++gi;
      REQUIRE(d.groundtruth[gi].t_ns == d.frames[f].t_ns);
      const Pose T_C_G = (d.groundtruth[gi].T * T_O_C).inverse();
      CHECK(d.frames[f].features.size() >= 30);
      for (std::size_t i = 0; i < d.frames[f].features.size(); ++i) {
        const ObservationTruth& t = d.frame_truth[f][i];
        const Vec3 p_C = T_C_G * d.landmarks_G[static_cast<std::size_t>(t.landmark)];
        const auto uv = camera->project(p_C);
        REQUIRE(uv);
        CHECK((*uv - d.frames[f].features[i].uv).norm() < 1e-6);
        CHECK(p_C.norm() <= 1.5 * o.camera.max_depth_m);
        ++checked;
      }
    }
    CHECK(checked > 60 * d.frames.size());
  }
  SECTION("with noise: 1 px errors, a few outliers, KLT-like track lengths") {
    const SimulatedData d = simulate(robot, o, 9);
    double sum2 = 0;
    std::size_t inliers = 0, outliers = 0;
    std::map<std::int64_t, int> length;
    for (std::size_t f = 0; f < d.frames.size(); ++f) {
      for (std::size_t i = 0; i < d.frames[f].features.size(); ++i) {
        const ObservationTruth& t = d.frame_truth[f][i];
        REQUIRE(t.feature_id == d.frames[f].features[i].feature_id);
        ++length[t.feature_id];
        const double e2 = (d.frames[f].features[i].uv - t.uv_true).squaredNorm();
        if (t.outlier) {
          ++outliers;
          CHECK(std::sqrt(e2) > 2.0);
        } else {
          ++inliers;
          sum2 += e2;
        }
      }
    }
    const double rms_per_axis = std::sqrt(sum2 / (2.0 * inliers));
    CHECK(rms_per_axis == Approx(robot.camera.pixel_noise_sigma).epsilon(0.05));
    const double outlier_share = static_cast<double>(outliers) / (inliers + outliers);
    CHECK(outlier_share == Approx(o.camera.outlier_fraction).epsilon(0.3));
    double mean_length = 0;
    for (const auto& e : length) mean_length += e.second;
    mean_length /= length.size();
    CHECK(mean_length > 5.0);
    CHECK(mean_length < 40.0);
  }
}

TEST_CASE("A closed loop ends near its start", "[sim]") {
  SimulatorOptions o = builtinScenario("short");
  o.script = "loop 1.0 1 1; align";
  o.loop_length_m = 40.0;
  o.loop_wiggle_m = 0.5;
  o.max_duration_s = 0.0;
  o.terrain.half_extent_m = 0.0;
  o.terrain_map.seeds.clear();
  o.terrain_map.along_loop = "lawn carpet";
  const SimulatedData d = simulate(simRobot(), o, 21);
  INFO("distance " << d.summary.distance_m << " m, end error " << d.summary.end_position_error_m << " m, "
                   << d.summary.end_yaw_error_rad << " rad");
  CHECK(d.summary.distance_m == Approx(40.0).epsilon(0.1));
  CHECK(d.summary.end_position_error_m < 0.3);
  CHECK(d.summary.end_yaw_error_rad < 2.0 * M_PI / 180.0);
  CHECK(d.summary.terrains.size() == 2);
  // At rest at both ends.
  CHECK(d.imu_truth.front().v_G_I.norm() < 1e-12);
  CHECK(d.imu_truth.back().v_G_I.norm() < 1e-3);
}

TEST_CASE("True xi: terrain blends, random walk, plausible values", "[sim]") {
  XiProcessOptions xo;
  SlipOptions so;
  TrueXi xi(xo, so, TerrainType::kLawn, 4);
  xi.extendTo(100.0);
  CHECK((xi.xiValue(0.0) - nominalXi(TerrainType::kLawn)).norm() < 1e-12);
  xi.setTerrain(TerrainType::kCeramicTiles, 50.0);
  const Xi before = xi.xiValue(49.99), after = xi.xiValue(50.0 + xo.transition_s + 0.01);
  CHECK((after - before - (nominalXi(TerrainType::kCeramicTiles) - nominalXi(TerrainType::kLawn))).norm() < 0.01);
  CHECK((xi.xiValue(20.0) - nominalXi(TerrainType::kLawn)).norm() > 1e-4);  // it wanders
  for (const auto& e : terrainTypeNames()) {
    const Xi n = nominalXi(e.second);
    CHECK(xiProblem(n).empty());
    CHECK(std::abs(n(XiIndex::X_v)) < 0.05);
    CHECK(n(XiIndex::Y_l) >= 0.25);
    CHECK(n(XiIndex::Y_l) <= 0.35);
    CHECK(-n(XiIndex::Y_r) >= 0.25);
    CHECK(-n(XiIndex::Y_r) <= 0.35);
    CHECK(n(XiIndex::Y_l) != -n(XiIndex::Y_r));
    CHECK(n(XiIndex::alpha_l) >= 0.85);
    CHECK(n(XiIndex::alpha_r) <= 1.0);
  }
}

namespace {
std::string folderBytes(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir))
    if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  std::string all;
  for (const auto& f : files) {
    std::ifstream in(f, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    all += std::filesystem::relative(f, dir).string() + "\n" + ss.str();
  }
  return all;
}
}  // namespace

TEST_CASE("Same seed, same bytes, different seeds differ", "[sim]") {
  const SkidvioConfig config = loadConfigFile(std::string(SKIDVIO_SOURCE_DIR) + "/config/sim_robot.yaml");
  SimulatorOptions o = builtinScenario("short");
  o.max_duration_s = 8.0;
  // A folder of its own: two test runs at once (two build trees) must not share one.
  const skidvio::test::TempDir tmp;
  const auto root = tmp.path();
  auto run = [&](std::uint64_t seed, const std::string& name) {
    const auto dir = root / name;
    writeSimulatedDataset(simulate(config.robot, o, seed), dir);
    writeSimulationConfig(config, o, seed, dir);
    return folderBytes(dir);
  };
  const std::string a = run(1, "a"), b = run(1, "b"), c = run(2, "c");
  CHECK(a.size() > 100000);
  CHECK(std::hash<std::string>{}(a) == std::hash<std::string>{}(b));
  CHECK(a == b);
  CHECK(a != c);
  for (const char* f : {"imu0/data.csv", "wheel0/data.csv", "cam0/tracks.csv", "groundtruth/data.csv",
                        "gps0/data.csv", "truth/xi.csv", "config.yaml", "simulator.yaml"})
    CHECK(std::filesystem::exists(root / "a" / f));
}

TEST_CASE("Simulator options round-trip through YAML", "[sim]") {
  for (const std::string& name : scenarioNames()) {
    SimulatorOptions o = builtinScenario(name);
    const std::string text = simulatorOptionsYaml(o, 5);
    YAML::Node doc = parseYaml(text, "sim.yaml");
    ConfigReader root(doc, "sim.yaml");
    std::string seed;
    root.read("seed", seed);
    const SimulatorOptions back = readSimulatorOptions(root, "short");
    root.finish();
    CHECK(seed == "5");
    CHECK(simulatorOptionsYaml(back, 5) == text);
  }
  YAML::Node bad = parseYaml("scenario: hills\nterrain:\n  max_slop_deg: 3\n", "bad.yaml");
  ConfigReader root(bad, "bad.yaml");
  readSimulatorOptions(root, "short");
  CHECK_THROWS_WITH(root.finish(), Catch::Contains("bad.yaml:3") && Catch::Contains("max_slop_deg"));
  YAML::Node bad_script = parseYaml("script: 'stop 1; jump 3'\n", "s.yaml");
  ConfigReader root2(bad_script, "s.yaml");
  CHECK_THROWS_WITH(readSimulatorOptions(root2, "short"), Catch::Contains("s.yaml:1") && Catch::Contains("jump"));
}
