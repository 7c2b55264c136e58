#pragma once
/// The simulator: drives the robot through a scenario over the terrain and
/// produces every sensor stream with its ground truth, in memory
/// (docs/simulator.md). dataset_export.h writes the result as a dataset folder.
///
/// Determinism: one std::mt19937_64 seeded with `seed` draws the seeds of
/// the independent streams (terrain, paths, xi, IMU, wheels, GPS, world,
/// camera) in a fixed order, so the same seed gives the same data, and
/// changing one sensor's noise does not change the motion.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/robot_config.h"
#include "core/sensor_data.h"
#include "core/xi_file.h"
#include "tools/sim/feature_tracks.h"
#include "tools/sim/landmark_world.h"
#include "tools/sim/terrain.h"
#include "tools/sim/terrain_map.h"
#include "tools/sim/simulator_options.h"

namespace skidvio::sim {

/// True IMU quantities at one sample (frame I), before noise and bias.
struct ImuTruth {
  TimeNs t_ns = 0;
  Vec3 w_I = Vec3::Zero();   ///< rad/s
  Vec3 a_I = Vec3::Zero();   ///< specific force R_G_I^T (a_G - g), m/s^2
  Vec3 b_g = Vec3::Zero();   ///< gyro bias in the measurement, rad/s
  Vec3 b_a = Vec3::Zero();   ///< accel bias in the measurement, m/s^2
  Vec3 v_G_I = Vec3::Zero();  ///< velocity of I in G, m/s
};

struct SimulationSummary {
  double duration_s = 0.0;
  double distance_m = 0.0;            ///< planar path length of O
  double end_position_error_m = 0.0;  ///< |p_G_O(end) - p_G_O(start)|
  double end_yaw_error_rad = 0.0;     ///< |yaw(end) - yaw(start)|
  std::vector<std::string> terrains;  ///< types visited, in order of first visit
  int slip_events = 0;
  double max_slope_rad = 0.0;         ///< steepest ground under the robot
  std::size_t landmarks = 0;
  std::size_t tracks = 0;
  std::size_t observations = 0;
};

struct SimulatedData {
  // What goes into the dataset folder.
  std::vector<ImuSample> imu;
  std::vector<WheelSample> wheels;
  std::vector<FeatureFrame> frames;       ///< cam0/tracks.csv
  std::vector<StampedPose> groundtruth;   ///< T_G_O
  std::vector<GpsSample> gps;
  std::vector<StampedXi> xi_truth;        ///< without slip
  // Truth beyond the files, for tests and evaluation.
  std::vector<ImuTruth> imu_truth;        ///< one per imu sample
  std::vector<WheelSample> wheels_true;   ///< true track speeds, one per wheel sample
  std::vector<bool> wheel_slip;           ///< a slip event was active, one per wheel sample
  std::vector<Pose> camera_poses;         ///< T_G_C, one per frame
  std::vector<std::vector<ObservationTruth>> frame_truth;  ///< one per frame, aligned with features
  std::vector<Vec3> landmarks_G;
  // The world itself, for the image renderer (image_renderer.h).
  std::shared_ptr<const Terrain> terrain;
  std::shared_ptr<const TerrainMap> terrain_map;
  std::shared_ptr<const LandmarkWorld> world;
  /// Seed of the renderer's texture and image noise: drawn from the master
  /// generator after every other stream's seed, so it changes none of them.
  std::uint64_t render_seed = 0;
  SimulationSummary summary;
};

/// Progress report: simulated seconds so far (-1 while the camera pass runs).
using ProgressCallback = std::function<void(double simulated_s)>;

/// Runs the scenario. Throws InputError for a bad path file and
/// std::invalid_argument for inconsistent options.
SimulatedData simulate(const RobotConfig& robot, const SimulatorOptions& options, std::uint64_t seed,
                       const ProgressCallback& progress = {});

}  // namespace skidvio::sim
