#include "tools/sim/simulator_options.h"

#include <sstream>
#include <stdexcept>

namespace skidvio::sim {

const std::vector<std::string>& scenarioNames() {
  static const std::vector<std::string> names = {"paper-loop", "terrain-tour", "hills", "degenerate", "short"};
  return names;
}

SimulatorOptions builtinScenario(const std::string& name) {
  SimulatorOptions o;
  o.scenario = name;
  if (name == "short") {
    o.script =
        "straight 3 0.8; arc 3 120 0.9; spin -180 45; stop 3; arc 2 -150 0.7; straight 5 1.3; arc 6 90 1.2; "
        "spin 270 60; arc 1.5 200 0.6; straight 3 0.6";
    o.max_duration_s = 60.0;
    o.terrain.max_slope_deg = 6.0;
    o.terrain.half_extent_m = 30.0;
    o.terrain.min_feature_m = 5.0;
    o.terrain.max_feature_m = 12.0;
    o.terrain_map.default_type = TerrainType::kAsphalt;
    o.terrain_map.seeds = {{0.0, 0.0, TerrainType::kAsphalt},
                           {7.0, 5.0, TerrainType::kLawn},
                           {-3.0, 8.0, TerrainType::kCementBrick}};
    o.slip.mean_interval_s = 15.0;
  } else if (name == "paper-loop") {
    o.script = "loop 1.2 3 2; align";
    o.start_still_s = 5.0;
    o.loop_length_m = 630.0;
    o.loop_wiggle_m = 3.0;
    o.terrain.max_slope_deg = 3.0;
    o.terrain.half_extent_m = 0.0;
    o.terrain.min_feature_m = 10.0;
    o.terrain.max_feature_m = 30.0;
    o.terrain_map.default_type = TerrainType::kCementBrick;
    o.terrain_map.along_loop =
        "cement_brick ceramic_tiles cement_brick ceramic_tiles cement_brick ceramic_tiles";
  } else if (name == "terrain-tour") {
    o.script = "loop 1.0 2 1; align";
    o.start_still_s = 5.0;
    o.loop_length_m = 250.0;
    o.loop_wiggle_m = 1.5;
    o.terrain.max_slope_deg = 5.0;
    o.terrain.half_extent_m = 0.0;
    o.terrain_map.along_loop = "asphalt lawn cement_brick wooden_bridge muddy_road ceramic_tiles carpet wooden_floor";
  } else if (name == "hills") {
    o.script = "loop 1.0 1 1; align";
    o.start_still_s = 5.0;
    o.loop_length_m = 200.0;
    o.loop_wiggle_m = 1.0;
    o.terrain.max_slope_deg = 10.0;
    o.terrain.half_extent_m = 0.0;
    o.terrain.bump_count = 40;
    o.terrain.min_feature_m = 8.0;
    o.terrain.max_feature_m = 18.0;
    o.terrain_map.default_type = TerrainType::kLawn;
    o.terrain_map.along_loop = "lawn muddy_road lawn asphalt";
  } else if (name == "degenerate") {
    o.script = "straight 30 1.0; arc 4 360 0.8; straight 25 1.2; arc 8 -270 1.0; straight 20 0.6; stop 5; "
               "straight 15 1.5";
    o.start_still_s = 5.0;
    o.terrain.max_slope_deg = 2.0;
    o.terrain.center = Vec2(20.0, 0.0);
    o.terrain.half_extent_m = 50.0;
    o.terrain_map.default_type = TerrainType::kAsphalt;
    o.slip.enabled = false;
    // The true xi stays the asphalt's: with its slow random walk the open-loop
    // straights curved (yaw rate -0.006 .. -0.029 rad/s, as much as the
    // general motion of paper-loop) and the arcs' rate varied by 5 %, so the
    // stretches were not the degenerate motions of the lemma they stand for.
    o.xi.random_walk = false;
  } else {
    std::string valid;
    for (const std::string& n : scenarioNames()) valid += (valid.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown scenario '" + name + "' (valid: " + valid + ")");
  }
  return o;
}

namespace {

void readTerrain(ConfigReader in, TerrainOptions& t) {
  in.read("enabled", t.enabled);
  in.readInRange("max_slope_deg", t.max_slope_deg, 0.0, 30.0);
  in.readInRange("bump_count", t.bump_count, 0, 1000);
  in.readInRange("ramp_count", t.ramp_count, 0, 100);
  in.readPositive("min_feature_m", t.min_feature_m);
  in.readPositive("max_feature_m", t.max_feature_m);
  if (t.max_feature_m < t.min_feature_m) throw in.error("max_feature_m", "must be >= min_feature_m");
  in.read("center", t.center);
  in.readNonNegative("half_extent_m", t.half_extent_m);
  in.readNonNegative("start_flat_radius_m", t.start_flat_radius_m);
  in.readNonNegative("start_flat_blend_m", t.start_flat_blend_m);
  std::vector<double> floors;
  if (in.read("flat_floors", floors)) {
    if (floors.size() % 4 != 0) throw in.error("flat_floors", "expected [x, y, radius, blend] groups of 4 numbers");
    t.flat_floors.clear();
    for (std::size_t i = 0; i < floors.size(); i += 4) {
      if (floors[i + 2] < 0 || floors[i + 3] < 0) throw in.error("flat_floors", "radius and blend must be >= 0");
      t.flat_floors.push_back({floors[i], floors[i + 1], floors[i + 2], floors[i + 3]});
    }
  }
}

void readTerrainMap(ConfigReader in, TerrainMapOptions& m) {
  in.readEnum("default", m.default_type, terrainTypeNames());
  if (in.read("along_loop", m.along_loop)) {
    std::istringstream words(m.along_loop);
    std::string w;
    while (words >> w) {
      bool ok = false;
      for (const auto& e : terrainTypeNames()) ok = ok || e.first == w;
      if (!ok) throw in.error("along_loop", "unknown terrain type '" + w + "'");
    }
  }
  ConfigReader seeds = in.child("seeds");
  bool any = false;
  std::vector<TerrainSeed> list;
  for (const auto& e : terrainTypeNames()) {
    std::vector<double> xy;
    if (!seeds.read(e.first, xy)) continue;
    any = true;
    if (xy.size() % 2 != 0) throw seeds.error(e.first, "expected a flat list of x, y pairs");
    for (std::size_t i = 0; i < xy.size(); i += 2) list.push_back({xy[i], xy[i + 1], e.second});
  }
  if (any) m.seeds = list;
}

void readXi(ConfigReader in, XiProcessOptions& x) {
  in.readPositive("transition_s", x.transition_s);
  in.read("random_walk", x.random_walk);
  in.readPositive("random_walk_knot_s", x.random_walk_knot_s);
  in.readPositive("random_walk_time_constant_s", x.random_walk_time_constant_s);
  in.readNonNegative("random_walk_sigma", x.random_walk_sigma);
  in.readInRange("alpha_scale", x.alpha_scale, 0.1, 10.0);
}

void readSlip(ConfigReader in, SlipOptions& s) {
  in.read("enabled", s.enabled);
  in.readPositive("mean_interval_s", s.mean_interval_s);
  in.readPositive("min_duration_s", s.min_duration_s);
  in.readPositive("max_duration_s", s.max_duration_s);
  if (s.max_duration_s < s.min_duration_s) throw in.error("max_duration_s", "must be >= min_duration_s");
  in.readNonNegative("max_lateral_mps", s.max_lateral_mps);
  in.readNonNegative("max_yaw_radps", s.max_yaw_radps);
  in.readPositive("reference_speed_mps", s.reference_speed_mps);
}

void readMotion(ConfigReader in, MotionOptions& m, DriverOptions& d) {
  in.readInRange("knot_period_s", m.knot_period_s, 0.01, 1.0);
  in.readPositive("max_linear_acc", m.max_linear_acc);
  in.readPositive("max_angular_acc", m.max_angular_acc);
  in.readPositive("max_wheel_speed", m.max_wheel_speed);
  in.readInRange("integration_step_s", m.integration_step_s, 1e-5, 0.01);
  in.readPositive("max_lateral_acc", d.max_lateral_acc);
  in.readPositive("lookahead_min_m", d.lookahead_min_m);
  in.readNonNegative("lookahead_gain_s", d.lookahead_gain_s);
  in.readPositive("stop_duration_s", d.stop_duration_s);
  in.readPositive("spin_rate_radps", d.spin_rate_radps);
  d.max_angular_acc = m.max_angular_acc;
  d.max_linear_acc = m.max_linear_acc;
}

void readWorld(ConfigReader in, WorldOptions& w) {
  in.readNonNegative("landmarks_per_m", w.landmarks_per_m);
  in.readNonNegative("min_distance_m", w.min_distance_m);
  in.readPositive("max_distance_m", w.max_distance_m);
  in.readInRange("ground_fraction", w.ground_fraction, 0.0, 1.0);
  in.readPositive("max_height_m", w.max_height_m);
  in.readPositive("wall_spacing_m", w.wall_spacing_m);
  in.readInRange("wall_points", w.wall_points, 0, 100000);
  in.readPositive("object_spacing_m", w.object_spacing_m);
  in.readInRange("object_points", w.object_points, 0, 100000);
}

void readCameraSim(ConfigReader in, CameraSimOptions& c) {
  in.readInRange("max_features", c.max_features, 1, 100000);
  in.readInRange("track_break_probability", c.track_break_probability, 0.0, 1.0);
  in.readInRange("outlier_fraction", c.outlier_fraction, 0.0, 1.0);
  in.readNonNegative("outlier_min_px", c.outlier_min_px);
  in.readNonNegative("outlier_max_px", c.outlier_max_px);
  in.readNonNegative("border_px", c.border_px);
  in.readPositive("min_depth_m", c.min_depth_m);
  in.readPositive("max_depth_m", c.max_depth_m);
}

void readSensors(ConfigReader in, SensorSimOptions& s) {
  in.read("noise", s.noise);
  in.read("initial_gyro_bias", s.initial_gyro_bias);
  in.read("initial_accel_bias", s.initial_accel_bias);
  in.readPositive("gps_rate_hz", s.gps_rate_hz);
  in.readNonNegative("gps_noise_m", s.gps_noise_m);
  in.readNonNegative("groundtruth_rate_hz", s.groundtruth_rate_hz);
  in.readNonNegative("xi_truth_rate_hz", s.xi_truth_rate_hz);
  in.readInRange("wheel_smoothing_s", s.wheel_smoothing_s, 0.0, 10.0);
  in.readInRange("camera_clock_offset_s", s.camera_clock_offset_s, -1.0, 1.0);
}

}  // namespace

SimulatorOptions readSimulatorOptions(ConfigReader& root, const std::string& fallback_scenario) {
  std::string name = fallback_scenario;
  root.read("scenario", name);
  SimulatorOptions o;
  try {
    o = builtinScenario(name);
  } catch (const std::invalid_argument& e) {
    throw root.error("scenario", e.what());
  }
  if (root.read("script", o.script)) {
    try {
      parseScript(o.script);
    } catch (const std::invalid_argument& e) {
      throw root.error("script", e.what());
    }
  }
  root.readNonNegative("start_still_s", o.start_still_s);
  root.readNonNegative("end_still_s", o.end_still_s);
  root.readNonNegative("max_duration_s", o.max_duration_s);
  root.readNonNegative("loop_length_m", o.loop_length_m);
  root.readNonNegative("loop_wiggle_m", o.loop_wiggle_m);
  root.read("path_file", o.path_file);
  readTerrain(root.child("terrain"), o.terrain);
  readTerrainMap(root.child("terrain_map"), o.terrain_map);
  readXi(root.child("xi"), o.xi);
  readSlip(root.child("slip"), o.slip);
  readMotion(root.child("motion"), o.motion, o.driver);
  readWorld(root.child("world"), o.world);
  readCameraSim(root.child("camera"), o.camera);
  readSensors(root.child("sensors"), o.sensors);
  return o;
}

void writeSimulatorOptions(ConfigWriter& out, const SimulatorOptions& o) {
  out.write("scenario", o.scenario, "base scenario");
  out.write("script", o.script, "maneuvers (docs/simulator.md)");
  out.write("start_still_s", o.start_still_s, "s");
  out.write("end_still_s", o.end_still_s, "s");
  out.write("max_duration_s", o.max_duration_s, "s, 0 = until the script ends");
  out.write("loop_length_m", o.loop_length_m, "m, 0 = no loop path");
  out.write("loop_wiggle_m", o.loop_wiggle_m, "m");
  out.write("path_file", o.path_file, "TUM file for follow maneuvers");

  const TerrainOptions& t = o.terrain;
  out.beginSection("terrain");
  out.write("enabled", t.enabled);
  out.write("max_slope_deg", t.max_slope_deg, "deg");
  out.write("bump_count", t.bump_count);
  out.write("ramp_count", t.ramp_count);
  out.write("min_feature_m", t.min_feature_m, "m");
  out.write("max_feature_m", t.max_feature_m, "m");
  out.write("center", Eigen::Matrix<double, 2, 1>(t.center), "m, G");
  out.write("half_extent_m", t.half_extent_m, "m, 0 = around the loop");
  out.write("start_flat_radius_m", t.start_flat_radius_m, "m");
  out.write("start_flat_blend_m", t.start_flat_blend_m, "m");
  std::vector<double> floors;
  for (const FlatFloor& f : t.flat_floors) floors.insert(floors.end(), {f.x, f.y, f.radius_m, f.blend_m});
  out.write("flat_floors", floors, "[x, y, radius, blend] m, repeated");
  out.endSection();

  out.beginSection("terrain_map");
  out.writeEnum("default", o.terrain_map.default_type, terrainTypeNames());
  out.write("along_loop", o.terrain_map.along_loop);
  out.beginSection("seeds");
  for (const auto& e : terrainTypeNames()) {
    std::vector<double> xy;
    for (const TerrainSeed& s : o.terrain_map.seeds)
      if (s.type == e.second) xy.insert(xy.end(), {s.x, s.y});
    if (!xy.empty()) out.write(e.first, xy, "[x, y] m, repeated");
  }
  out.endSection();
  out.endSection();

  out.beginSection("xi");
  out.write("transition_s", o.xi.transition_s, "s");
  out.write("random_walk", o.xi.random_walk);
  out.write("random_walk_knot_s", o.xi.random_walk_knot_s, "s");
  out.write("random_walk_time_constant_s", o.xi.random_walk_time_constant_s, "s");
  out.write("random_walk_sigma", o.xi.random_walk_sigma, "[m, m, m, -, -]");
  out.write("alpha_scale", o.xi.alpha_scale, "-, times the nominal alphas of every terrain");
  out.endSection();

  out.beginSection("slip");
  out.write("enabled", o.slip.enabled);
  out.write("mean_interval_s", o.slip.mean_interval_s, "s");
  out.write("min_duration_s", o.slip.min_duration_s, "s");
  out.write("max_duration_s", o.slip.max_duration_s, "s");
  out.write("max_lateral_mps", o.slip.max_lateral_mps, "m/s");
  out.write("max_yaw_radps", o.slip.max_yaw_radps, "rad/s");
  out.write("reference_speed_mps", o.slip.reference_speed_mps, "m/s");
  out.endSection();

  out.beginSection("motion");
  out.write("knot_period_s", o.motion.knot_period_s, "s");
  out.write("max_linear_acc", o.motion.max_linear_acc, "m/s^2");
  out.write("max_angular_acc", o.motion.max_angular_acc, "rad/s^2");
  out.write("max_wheel_speed", o.motion.max_wheel_speed, "m/s");
  out.write("integration_step_s", o.motion.integration_step_s, "s");
  out.write("max_lateral_acc", o.driver.max_lateral_acc, "m/s^2");
  out.write("lookahead_min_m", o.driver.lookahead_min_m, "m");
  out.write("lookahead_gain_s", o.driver.lookahead_gain_s, "s");
  out.write("stop_duration_s", o.driver.stop_duration_s, "s");
  out.write("spin_rate_radps", o.driver.spin_rate_radps, "rad/s");
  out.endSection();

  out.beginSection("world");
  out.write("landmarks_per_m", o.world.landmarks_per_m, "per m of path");
  out.write("min_distance_m", o.world.min_distance_m, "m");
  out.write("max_distance_m", o.world.max_distance_m, "m");
  out.write("ground_fraction", o.world.ground_fraction);
  out.write("max_height_m", o.world.max_height_m, "m");
  out.write("wall_spacing_m", o.world.wall_spacing_m, "m");
  out.write("wall_points", o.world.wall_points);
  out.write("object_spacing_m", o.world.object_spacing_m, "m");
  out.write("object_points", o.world.object_points);
  out.endSection();

  out.beginSection("camera");
  out.write("max_features", o.camera.max_features);
  out.write("track_break_probability", o.camera.track_break_probability, "per frame");
  out.write("outlier_fraction", o.camera.outlier_fraction);
  out.write("outlier_min_px", o.camera.outlier_min_px, "px");
  out.write("outlier_max_px", o.camera.outlier_max_px, "px");
  out.write("border_px", o.camera.border_px, "px");
  out.write("min_depth_m", o.camera.min_depth_m, "m");
  out.write("max_depth_m", o.camera.max_depth_m, "m");
  out.endSection();

  out.beginSection("sensors");
  out.write("noise", o.sensors.noise);
  out.write("initial_gyro_bias", o.sensors.initial_gyro_bias, "rad/s");
  out.write("initial_accel_bias", o.sensors.initial_accel_bias, "m/s^2");
  out.write("gps_rate_hz", o.sensors.gps_rate_hz, "Hz");
  out.write("gps_noise_m", o.sensors.gps_noise_m, "m");
  out.write("groundtruth_rate_hz", o.sensors.groundtruth_rate_hz, "Hz, 0 = IMU rate");
  out.write("xi_truth_rate_hz", o.sensors.xi_truth_rate_hz, "Hz, 0 = wheel rate");
  out.write("wheel_smoothing_s", o.sensors.wheel_smoothing_s, "s, moving-average window of the wheel stream, 0 = none");
  out.write("camera_clock_offset_s", o.sensors.camera_clock_offset_s,
            "s, frames are stamped their capture time minus this (camera.time_offset_s undoes it)");
  out.endSection();
}

}  // namespace skidvio::sim
