#pragma once
/// Options of the estimator composition (issue 4/5): which constraints run,
/// with what noise, and the window. Every field has an in-class default; the
/// config layer (tools) fills them from YAML.
#include "core/icr_model.h"
#include "filter/divergence_monitor.h"
#include "filter/imu_propagator.h"
#include "filter/initializer.h"
#include "filter/keyframe_policy.h"
#include "filter/manifold_updater.h"
#include "filter/msckf_updater.h"
#include "filter/odometry_updater.h"
#include "filter/zero_velocity_update.h"

namespace skidvio {

/// How the wheel speeds become motion (paper Tables: with / without xi).
enum class KinematicsMode {
  kXi,          ///< the five ICR parameters estimated online (the paper's method)
  kOrdinary,    ///< xi fixed at [0, b/2, -b/2, 1, 1] (differential drive, "without xi")
  kOrdinaryB,   ///< differential drive with only the track width b estimated
};

/// How xi is treated: estimated, fixed, or only b (the robot's geometry and
/// the prior come from the robot config, core/robot_config.h).
struct XiOptions {
  KinematicsMode mode = KinematicsMode::kXi;
  Xi xi_prior = differentialDriveXi(0.56);
  Xi xi_prior_sigma = (Xi() << 0.05, 0.1, 0.1, 0.1, 0.1).finished();
  double track_width_m = 0.56;          ///< b of the ordinary modes
  double track_width_sigma_m = 0.1;     ///< prior sigma of b in ordinary-b
  /// Hold xi's random walk while the recent motion makes it unidentifiable.
  bool hold_xi_when_degenerate = false;
  double degeneracy_window_s = 10.0;
  /// Smallest signal-to-noise excitation (generalized eigenvalue of the
  /// observability Gram matrix over its noise Gram matrix, ~1 for noise only)
  /// of every direction of xi for the motion to count as identifying xi
  /// (filter/xi_observability.h, docs/odometry_constraint.md "Degeneracy flag").
  double degeneracy_min_excitation = 10.0;
};

/// The terrain constraints on a clone whose interval from the previous clone
/// overlaps an IMU gap (docs/filter_state.md "IMU gaps"). Across a gap
/// nothing measures the tilt but these constraints, and their usual noise is
/// sized as a weak helper next to the accelerometer: at a slope onset they
/// hold the bridged attitude level with false confidence.
struct ImuGapConstraintOptions {
  /// rad/sqrt(m): lower bound of the odometry roll/pitch roughness on such
  /// intervals (the terrain's slope changes over the distance driven).
  double odometry_roll_pitch_per_sqrt_m = 0.02;
  /// Apply the ground-manifold update to such clones. Off: its tilt rows
  /// would pin the clone to the surface fitted before the gap.
  bool manifold = false;
};

/// Limits from the data (docs/config.md "Limits from the data"): each limit
/// that depends on sampling is a multiple of its stream's measured median
/// spacing (core/sample_spacing.h). The configured rates are the answer until
/// a stream has a few samples, and a measured rate more than
/// rate_mismatch_warning away from them is reported.
struct SamplingLimitOptions {
  double imu_rate_hz = 200.0;    ///< imu.rate_hz of the robot config
  double wheel_rate_hz = 100.0;  ///< wheels.rate_hz of the robot config
  /// An IMU spacing above this many median spacings is a gap. 5: the
  /// 25 ms of a 200 Hz IMU; 167 ms at 30 Hz.
  double imu_gap_spacings = 5.0;
  /// s; > 0 fixes the IMU gap limit instead (imu_gap.max_gap_s).
  double imu_max_gap_s = 0.0;
  /// A wheel spacing above this many median spacings skips the odometry
  /// interval. 10: the 0.1 s of 100 Hz encoders; 1 s at 10 Hz.
  double wheel_gap_spacings = 10.0;
  /// s; > 0 fixes the wheel gap limit instead (odometry.max_sample_gap_s).
  double wheel_max_gap_s = 0.0;
  /// The still and initialization windows hold at least this many samples
  /// (they are longer than still_window_s / init_window_s when the rates are low).
  int still_imu_samples = 10, still_wheel_samples = 4;
  int init_imu_samples = 20, init_wheel_samples = 5;
  /// The still detector's trailing part holds at least this many samples.
  int recent_imu_samples = 3, recent_wheel_samples = 2;
  /// |measured / configured rate - 1| above which the run reports it.
  double rate_mismatch_warning = 0.2;
};

/// Readings no sensor on a ground robot gives: rejected and counted, never
/// integrated (a single 30 rad/s gyro spike made `short` drift 957 %).
struct SampleRangeOptions {
  double max_gyro_rad_s = 10.0;       ///< per axis; a skid-steer robot turns at a few rad/s at most
  double max_accel_m_s2 = 100.0;      ///< per axis, ~10 g
  double max_wheel_speed_m_s = 10.0;  ///< per track
  /// rad/s per axis: a gyro sample this far from both neighbours, which agree
  /// with each other within half of it, is a one-sample spike (no robot's
  /// angular acceleration does that: 3 rad/s in 5 ms is 600 rad/s^2) and is
  /// replaced by its neighbours' interpolation; 0 = off.
  double max_gyro_spike_rad_s = 3.0;
};

/// The camera-IMU time offset t_d estimated in the state, beyond the
/// config's camera.time_offset_s (docs/camera_time_offset.md).
struct CameraTimeOffsetOptions {
  bool estimate = true;
  double sigma_s = 0.01;   ///< prior sigma of t_d, s
  /// Keys are placed at most this far from the frame's stamp; an estimate
  /// beyond it is reset to 0 with the prior sigma (an event), s.
  double max_abs_s = 0.1;
  /// The capture Jacobian's body rate is the mean gyro reading over this
  /// window centred on the key (gyroRateAround), s; a camera keyframe then
  /// waits for the window's second half of IMU samples. 0: the one reading
  /// at the key. 0.1 s: on 20 drawn robots with IMUs >= 10x t_d went from 0
  /// to 100 % inside 3 sigma and their drift from 0.64 to 0.54 %
  /// (docs/camera_time_offset.md "Rate window").
  double rate_window_s = 0.1;
};

struct EstimatorOptions {
  int max_clones = 20;
  bool use_camera = true;
  bool use_wheels = true;
  bool use_zupt = true;
  XiOptions kinematics;
  PropagatorParams propagation;
  InitializerOptions initialization;
  double init_window_s = 1.0;       ///< data used for the initialization (at least sampling.init_*_samples)
  SamplingLimitOptions sampling;
  SampleRangeOptions sample_range;
  DivergenceOptions divergence;
  KeyframePolicyOptions keyframes;
  MsckfOptions msckf;
  OdometryUpdateOptions odometry;
  ZeroVelocityOptions zupt;
  ManifoldOptions manifold;  ///< ground-manifold pseudo-measurements (enabled: on/off)
  ImuGapConstraintOptions imu_gap;  ///< constraints across IMU gaps (the gap's process noise: propagation.gap)
  CameraTimeOffsetOptions camera_time_offset;
  double still_window_s = 0.5;      ///< data that must be still for a zero-velocity update (at least sampling.still_*_samples)
  /// Without a camera frame for this long, keyframes come from the wheels
  /// alone (wheel-inertial mode), until frames return.
  double camera_timeout_s = 0.5;
  /// A robot parked longer than this still makes one keyframe, so the wheel
  /// buffer (kept from the last keyframe) stays bounded on any run length.
  double max_still_interval_s = 30.0;
  /// Zero-velocity updates at most this often while still (s).
  double zupt_interval_s = 0.1;
};

}  // namespace skidvio
