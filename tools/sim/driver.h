#pragma once
/// The robot's driver: a script of maneuvers turned into desired body speeds
/// (v forward, w yaw rate) once per command knot. Open-loop maneuvers
/// (stop, straight, arc, spin) end on the TRUE progress (distance, heading);
/// path maneuvers (loop, follow) use a pure-pursuit controller on the true
/// pose, with stops and spins in place spread along the path; align turns in
/// place back to yaw 0. Script syntax: docs/simulator.md "Scripts".
#include <string>
#include <vector>

#include "core/types.h"
#include "tools/sim/path.h"

namespace skidvio::sim {

enum class ManeuverKind { kStop, kStraight, kArc, kSpin, kLoop, kFollow, kAlign };

struct Maneuver {
  ManeuverKind kind = ManeuverKind::kStop;
  double duration_s = 0.0;  ///< stop
  double distance_m = 0.0;  ///< straight
  double radius_m = 0.0;    ///< arc
  double angle_rad = 0.0;   ///< arc, spin: positive turns left
  double speed_mps = 0.0;   ///< straight, arc, loop, follow
  double rate_radps = 0.0;  ///< spin
  int stops = 0;            ///< loop, follow: stops spread along the path
  int spins = 0;            ///< loop, follow: full spins in place spread along the path
};

/// Parses "stop 3; straight 5 1.0; arc 4 90 0.8; spin -180 45; loop 1.2 3 2;
/// follow 1.0; align". Throws std::invalid_argument naming the bad item.
std::vector<Maneuver> parseScript(const std::string& text);

struct DriverOptions {
  double max_lateral_acc = 0.6;   ///< pure pursuit slows down in curves, m/s^2
  double lookahead_min_m = 1.0;   ///< pure-pursuit look-ahead at rest, m
  double lookahead_gain_s = 1.0;  ///< look-ahead grows by this times the speed, m per m/s
  double stop_duration_s = 4.0;   ///< each stop along a path, s
  double spin_rate_radps = 0.8;   ///< spins along a path and align, rad/s
  double max_angular_acc = 1.5;   ///< used to start braking a spin in time, rad/s^2
  double max_linear_acc = 0.8;    ///< used to brake at the end of a path, m/s^2
};

/// What the driver sees at a knot: the true planar pose.
struct DriverInput {
  double t = 0.0;    ///< s since start
  Vec2 p = Vec2::Zero();  ///< x-y in G, m
  double yaw = 0.0;  ///< horizontal yaw of O, rad (wrapped)
  double speed = 0.0;  ///< current desired forward speed, m/s
};

struct DriveTarget {
  double v = 0.0;  ///< desired forward speed, m/s
  double w = 0.0;  ///< desired yaw rate, rad/s
  bool finished = false;
};

class Driver {
 public:
  /// loop and follow maneuvers drive loop_path and follow_path respectively.
  Driver(std::vector<Maneuver> script, const DriverOptions& options, Path loop_path, Path follow_path);

  DriveTarget update(const DriverInput& in);
  /// Index of the current maneuver (== script size when finished).
  std::size_t current() const { return index_; }

 private:
  void begin(const DriverInput& in);
  DriveTarget followPath(const Path& path, const Maneuver& m, const DriverInput& in, bool& done);
  DriveTarget spinToward(double remaining, double rate, bool& done) const;

  std::vector<Maneuver> script_;
  DriverOptions o_;
  Path loop_path_, follow_path_;
  std::size_t index_ = 0;
  bool started_ = false;
  // Progress of the current maneuver.
  double t0_ = 0.0, distance_ = 0.0, turned_ = 0.0, last_yaw_ = 0.0;
  Vec2 last_p_ = Vec2::Zero();
  std::size_t closest_ = 0;
  int next_event_ = 0;        // next stop/spin along the path
  int event_phase_ = 0;       // 0 driving, 1 stopping, 2 spinning
  double event_t0_ = 0.0, event_turned_ = 0.0;
};

}  // namespace skidvio::sim
