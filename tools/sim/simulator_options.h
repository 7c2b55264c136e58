#pragma once
/// Every option of the simulator (docs/simulator.md lists them with units and
/// defaults), the built-in scenarios, and their YAML read/write through the
/// strict ConfigReader. Sensor rates, noise and extrinsics are not here: they
/// come from the robot config (core/robot_config.h).
#include <string>
#include <vector>

#include "core/config_reader.h"
#include "tools/sim/driver.h"
#include "tools/sim/feature_tracks.h"
#include "tools/sim/landmark_world.h"
#include "tools/sim/terrain.h"
#include "tools/sim/terrain_map.h"
#include "tools/sim/true_xi.h"

namespace skidvio::sim {

/// Which terrain type is where: Voronoi seeds (terrain_map.h).
struct TerrainMapOptions {
  TerrainType default_type = TerrainType::kAsphalt;
  /// Types placed evenly along the loop path (one seed each, in order), e.g.
  /// "cement_brick ceramic_tiles". Needs loop_length_m > 0.
  std::string along_loop;
  std::vector<TerrainSeed> seeds;  ///< explicit seeds, G, m
};

/// Command generation and its physical limits (a Jackal-like robot).
struct MotionOptions {
  double knot_period_s = 0.1;     ///< wheel-speed command B-spline knot spacing, s
  double max_linear_acc = 0.8;    ///< m/s^2
  double max_angular_acc = 1.5;   ///< rad/s^2
  double max_wheel_speed = 1.6;   ///< m/s, per track
  double integration_step_s = 1e-3;  ///< RK4 step, s (at most)
};

/// Sensor-noise switches and the values the robot config does not hold.
struct SensorSimOptions {
  bool noise = true;  ///< false: exact IMU, wheels, pixels, GPS; zero biases; no outliers
  Vec3 initial_gyro_bias = Vec3(0.004, -0.003, 0.002);    ///< rad/s
  Vec3 initial_accel_bias = Vec3(0.05, -0.04, 0.03);      ///< m/s^2
  double gps_rate_hz = 1.0;        ///< Hz
  double gps_noise_m = 0.02;       ///< m, per axis
  double groundtruth_rate_hz = 0.0;  ///< Hz; 0: the IMU rate
  double xi_truth_rate_hz = 0.0;     ///< Hz; 0: the wheel rate
  /// Window of the causal moving average of the true track speeds that the
  /// wheel stream carries (controller odometry; its lag is about half the
  /// window), s; 0: the true speeds (wheel_smoothing.h).
  double wheel_smoothing_s = 0.0;
  /// How far the camera's clock lags the IMU's, s: every frame is stamped
  /// its capture time minus this, so a run needs camera.time_offset_s equal
  /// to it (or its online estimate) to see the frames at the right time.
  double camera_clock_offset_s = 0.0;
};

struct SimulatorOptions {
  std::string scenario = "short";  ///< the built-in scenario these options started from
  /// Maneuver script (driver.h parseScript). A stop of start_still_s is always
  /// prepended and a stop of end_still_s appended.
  std::string script;
  double start_still_s = 3.0;      ///< s at rest at the start (static initialization)
  double end_still_s = 3.0;        ///< s at rest at the end
  double max_duration_s = 0.0;     ///< s; 0: until the script ends
  double loop_length_m = 0.0;      ///< length of the loop path for `loop` maneuvers, m; 0: none
  double loop_wiggle_m = 1.0;      ///< lateral wiggles of the loop, m
  std::string path_file;           ///< TUM trajectory whose x-y `follow` maneuvers drive
  TerrainOptions terrain;
  TerrainMapOptions terrain_map;
  XiProcessOptions xi;
  SlipOptions slip;
  MotionOptions motion;
  DriverOptions driver;
  WorldOptions world;
  CameraSimOptions camera;
  SensorSimOptions sensors;
};

/// Names of the built-in scenarios: paper-loop, terrain-tour, hills,
/// degenerate, short.
const std::vector<std::string>& scenarioNames();

/// The options of a built-in scenario; std::invalid_argument for an unknown name.
SimulatorOptions builtinScenario(const std::string& name);

/// Reads a scenario file's root: `scenario: NAME` (optional; default
/// `fallback_scenario`) selects the base, every other key overrides it.
/// Does not call finish(); the caller does, after reading all sections.
SimulatorOptions readSimulatorOptions(ConfigReader& root, const std::string& fallback_scenario);
/// Writes every option, so that reading the result gives the same options.
void writeSimulatorOptions(ConfigWriter& out, const SimulatorOptions& options);

}  // namespace skidvio::sim
