#include "filter/estimator_config.h"

namespace skidvio {

const EnumNames<KinematicsMode>& kinematicsModeNames() {
  static const EnumNames<KinematicsMode> names = {
      {"xi", KinematicsMode::kXi}, {"ordinary", KinematicsMode::kOrdinary}, {"ordinary-b", KinematicsMode::kOrdinaryB}};
  return names;
}

void readEstimatorOptions(ConfigReader& in, EstimatorOptions& o) {
  in.readEnum("mode", o.kinematics.mode, kinematicsModeNames());
  in.readInRange("max_clones", o.max_clones, 2, 100);
  in.read("use_camera", o.use_camera);
  in.read("use_wheels", o.use_wheels);
  in.read("use_zupt", o.use_zupt);
  in.read("use_fej", o.propagation.use_fej);
  in.readPositive("track_width_sigma", o.kinematics.track_width_sigma_m);
  in.readPositive("init_window_s", o.init_window_s);
  in.readPositive("camera_timeout_s", o.camera_timeout_s);
  {
    ConfigReader k = in.child("keyframe");
    k.readPositive("min_translation_m", o.keyframes.min_translation_m);
    k.readPositive("min_rotation_deg", o.keyframes.min_rotation_deg);
    k.readPositive("max_interval_s", o.keyframes.max_interval_s);
    k.readNonNegative("min_interval_s", o.keyframes.min_interval_s);
    k.readPositive("max_still_interval_s", o.max_still_interval_s);
  }
  {
    ConfigReader m = in.child("msckf");
    m.readInRange("max_features", o.msckf.max_features, 1, 1000);
    m.readInRange("min_observations", o.msckf.min_observations, 2, 100);
    m.readPositive("chi2_multiplier", o.msckf.chi2_multiplier);
    m.readPositive("min_depth_m", o.msckf.triangulation.min_depth);
    m.readPositive("max_depth_m", o.msckf.triangulation.max_depth);
    m.readPositive("max_depth_to_baseline", o.msckf.triangulation.max_depth_to_baseline);
    m.readPositive("max_reprojection_error", o.msckf.triangulation.max_reprojection_error);
    m.readNonNegative("fej_max_discrepancy_sigma", o.msckf.fej_max_discrepancy_sigma);
    m.read("fej_reset_correction_m", o.msckf.fej_reset_correction_m);
    m.readNonNegative("low_parallax_depth_m", o.msckf.low_parallax_depth_m);
    m.readNonNegative("low_parallax_max_travel_m", o.msckf.low_parallax_max_travel_m);
    ConfigReader gf = m.child("ground_features");
    GroundFeatureOptions& g = o.msckf.ground;
    gf.read("enabled", g.enabled);
    gf.readPositive("max_height_m", g.max_height_m);
    gf.readPositive("max_distance_m", g.max_distance_m);
    gf.readPositive("sigma_m", g.sigma_m);
    gf.readNonNegative("sigma_slope", g.sigma_slope);
    gf.readNonNegative("sigma_curvature", g.sigma_curvature);
    gf.read("estimate_offset", g.estimate_offset);
    gf.readPositive("offset_sigma_m", g.offset_sigma_m);
    gf.readNonNegative("offset_walk_m_per_sqrt_s", g.offset_walk_m_per_sqrt_s);
  }
  {
    ConfigReader w = in.child("odometry");
    w.readNonNegative("z_per_sqrt_m", o.odometry.noise.z_per_sqrt_m);
    w.readNonNegative("roll_pitch_per_sqrt_m", o.odometry.noise.roll_pitch_per_sqrt_m);
    w.readPositive("chi2_multiplier", o.odometry.chi2_multiplier);
    w.readNonNegative("max_sample_gap_s", o.sampling.wheel_max_gap_s);
    w.readPositive("max_sample_gap_spacings", o.sampling.wheel_gap_spacings);
    w.readInRange("release_xi_after_rejections", o.odometry.release_xi_after_rejections, 0, 1000);
    w.readNonNegative("xi_release_sigma", o.odometry.xi_release_sigma);
    w.read("denoised_xi_jacobian", o.odometry.denoised_xi_jacobian);
    w.read("common_mode_bias_compensation", o.odometry.common_mode_bias_compensation);
    w.read("yaw_target_bias_compensation", o.odometry.yaw_target_bias_compensation);
    ConfigReader st = w.child("xi_step");
    XiStepDetectorOptions& x = o.odometry.xi_step;
    st.readNonNegative("window_s", x.window_s);
    st.readInRange("blocks", x.blocks, 1, 100);
    st.readNonNegative("min_block_z", x.min_block_z);
    st.readInRange("probability", x.probability, 0.5, 1.0 - 1e-12);
    st.readPositive("huber", x.huber);
    st.readNonNegative("inflation_scale", x.inflation_scale);
    st.readNonNegative("min_shift_z", x.min_shift_z);
    st.read("alphas_only", x.alphas_only);
  }
  {
    ConfigReader g = in.child("imu_gap");
    g.readNonNegative("max_gap_s", o.sampling.imu_max_gap_s);
    g.readPositive("max_gap_spacings", o.sampling.imu_gap_spacings);
    g.readNonNegative("sigma_gyro", o.propagation.gap.sigma_gyro);
    g.readNonNegative("sigma_accel", o.propagation.gap.sigma_accel);
    g.readNonNegative("roll_pitch_per_sqrt_m", o.imu_gap.odometry_roll_pitch_per_sqrt_m);
    g.read("manifold", o.imu_gap.manifold);
  }
  {
    ConfigReader h = in.child("health");
    h.read("divergence_recovery", o.divergence.enabled);
    h.readPositive("divergence_speed_abs_m_s", o.divergence.speed_abs_m_s);
    h.readPositive("divergence_speed_rel", o.divergence.speed_rel);
    h.readInRange("divergence_keyframes", o.divergence.speed_keyframes, 1, 1000);
    h.readPositive("jump_abs_m", o.divergence.jump_abs_m);
    h.readNonNegative("jump_rel", o.divergence.jump_rel);
    h.readInRange("divergence_rejection_streak", o.divergence.rejection_streak, 0, 100000);
    h.readPositive("max_gyro_rad_s", o.sample_range.max_gyro_rad_s);
    h.readPositive("max_accel_m_s2", o.sample_range.max_accel_m_s2);
    h.readPositive("max_wheel_speed_m_s", o.sample_range.max_wheel_speed_m_s);
    h.readNonNegative("max_gyro_spike_rad_s", o.sample_range.max_gyro_spike_rad_s);
  }
  {
    // Initial uncertainty (filter/initializer.h): every sigma of the first state.
    ConfigReader i = in.child("initialization");
    InitializerOptions& n = o.initialization;
    i.readPositive("sigma_roll_pitch_rad", n.sigma_roll_pitch);
    i.readPositive("sigma_velocity_still", n.sigma_velocity_still);
    i.readPositive("sigma_velocity_moving", n.sigma_velocity_moving);
    i.readPositive("sigma_gyro_bias_still", n.sigma_gyro_bias_still);
    i.readPositive("sigma_gyro_bias_moving", n.sigma_gyro_bias_moving);
    i.readPositive("sigma_accel_bias", n.sigma_accel_bias);
  }
  {
    ConfigReader z = in.child("zupt");
    z.readPositive("sigma_velocity", o.zupt.sigma_velocity);
    z.readPositive("sigma_gyro", o.zupt.sigma_gyro);
    z.readInRange("gate_probability", o.zupt.gate_probability, 0.5, 1.0 - 1e-12);
    z.readPositive("still_window_s", o.still_window_s);
    z.readPositive("max_wheel_speed", o.initialization.still.max_wheel_speed);
    z.readPositive("max_gyro_deviation", o.initialization.still.max_gyro_norm);
    z.readPositive("max_gyro_std", o.initialization.still.max_gyro_std);
    z.readPositive("noise_factor", o.initialization.still.noise_factor);
    z.readPositive("spike_factor", o.initialization.still.spike_factor);
    z.readPositive("max_accel_std", o.initialization.still.max_accel_std);
    z.readNonNegative("recent_s", o.initialization.still.recent_s);
  }
  {
    ConfigReader g = in.child("manifold");
    g.read("enabled", o.manifold.enabled);
    g.readPositive("sigma_position_m", o.manifold.sigma_position_m);
    g.readPositive("sigma_normal_rad", o.manifold.sigma_normal_rad);
    g.readPositive("reanchor_distance_m", o.manifold.reanchor_distance_m);
    g.read("prior_slope_from_attitude", o.manifold.prior_slope_from_attitude);
    g.readPositive("prior_sigma_curvature", o.manifold.prior_sigma_curvature);
    g.readPositive("prior_sigma_slope", o.manifold.prior_sigma_slope);
    g.readPositive("prior_sigma_offset_m", o.manifold.prior_sigma_offset_m);
    g.readPositive("chi2_multiplier", o.manifold.chi2_multiplier);
    g.read("remove_global_xy_yaw", o.manifold.remove_global_xy_yaw);
    g.readInRange("reset_after_gated", o.manifold.reset_after_gated, 0, 1000000);
    g.read("release_on_terrain_change", o.manifold.release_on_terrain_change);
    g.readNonNegative("random_walk_per_sqrt_m", o.manifold.sigma_rw_per_sqrt_m);
    {
      ConfigReader w = g.child("adaptive_walk");
      ManifoldAdaptiveWalkOptions& a = o.manifold.adaptive_walk;
      w.read("enabled", a.enabled);
      w.readInRange("window", a.window, 1, 100000);
      w.readPositive("noise_position_m", a.noise_position_m);
      w.readPositive("noise_normal_rad", a.noise_normal_rad);
      w.readPositive("threshold", a.threshold);
      w.readPositive("hold_m", a.hold_m);
      w.readInRange("min_scale", a.min_scale, NumberRange{0.0, 1.0, false, true});
    }
    g.readNonNegative("random_walk_per_sqrt_s", o.manifold.sigma_rw_per_sqrt_s);
  }
  {
    ConfigReader d = in.child("degeneracy");
    d.readPositive("window_s", o.kinematics.degeneracy_window_s);
    d.readInRange("min_excitation", o.kinematics.degeneracy_min_excitation, 1.0, 1e12);
    d.read("hold_xi", o.kinematics.hold_xi_when_degenerate);
  }
  {
    ConfigReader t = in.child("camera_time_offset");
    t.read("estimate", o.camera_time_offset.estimate);
    t.readPositive("sigma_s", o.camera_time_offset.sigma_s);
    t.readNonNegative("rate_window_s", o.camera_time_offset.rate_window_s);
    t.readInRange("max_abs_s", o.camera_time_offset.max_abs_s, NumberRange{0.0, 1.0, false, true});
  }
}

void writeEstimatorOptions(ConfigWriter& out, const EstimatorOptions& o) {
  out.writeEnum("mode", o.kinematics.mode, kinematicsModeNames(), "xi | ordinary | ordinary-b");
  out.write("max_clones", o.max_clones, "clones in the window");
  out.write("use_camera", o.use_camera);
  out.write("use_wheels", o.use_wheels);
  out.write("use_zupt", o.use_zupt);
  out.write("use_fej", o.propagation.use_fej);
  out.write("track_width_sigma", o.kinematics.track_width_sigma_m, "m, prior sigma of b in ordinary-b");
  out.write("init_window_s", o.init_window_s, "s");
  out.write("camera_timeout_s", o.camera_timeout_s, "s without frames before wheel-inertial keyframes");
  out.beginSection("keyframe");
  out.write("min_translation_m", o.keyframes.min_translation_m, "m");
  out.write("min_rotation_deg", o.keyframes.min_rotation_deg, "deg");
  out.write("max_interval_s", o.keyframes.max_interval_s, "s, while moving");
  out.write("min_interval_s", o.keyframes.min_interval_s, "s");
  out.write("max_still_interval_s", o.max_still_interval_s, "s, one keyframe this often when parked");
  out.endSection();
  out.beginSection("msckf");
  out.write("max_features", o.msckf.max_features, "per update");
  out.write("min_observations", o.msckf.min_observations);
  out.write("chi2_multiplier", o.msckf.chi2_multiplier);
  out.write("min_depth_m", o.msckf.triangulation.min_depth, "m");
  out.write("max_depth_m", o.msckf.triangulation.max_depth, "m");
  out.write("max_depth_to_baseline", o.msckf.triangulation.max_depth_to_baseline, "depth / largest baseline");
  out.write("max_reprojection_error", o.msckf.triangulation.max_reprojection_error, "normalized units (px / f)");
  out.write("fej_max_discrepancy_sigma", o.msckf.fej_max_discrepancy_sigma,
            "pixel sigmas between first-estimate and current projections above which a track drops FEJ, 0 = no check");
  out.write("fej_reset_correction_m", o.msckf.fej_reset_correction_m,
            "m: clones corrected more get their first estimate moved, nullspace kept; < 0 = never, 0 = always");
  out.write("low_parallax_depth_m", o.msckf.low_parallax_depth_m,
            "m: tracks without parallax are used at this depth along their anchor bearing (rotation only); 0 = dropped");
  out.write("low_parallax_max_travel_m", o.msckf.low_parallax_max_travel_m,
            "m: only when the IMU moved at most this between the track's clones (turning in place, standing)");
  out.beginSection("ground_features");
  out.write("enabled", o.msckf.ground.enabled, "a height row for ground points near the robot (metric scale)");
  out.write("max_height_m", o.msckf.ground.max_height_m, "m, |height| in the nearest clone's odometer frame");
  out.write("max_distance_m", o.msckf.ground.max_distance_m, "m, horizontal distance from that frame's origin");
  out.write("sigma_m", o.msckf.ground.sigma_m, "m, ground roughness");
  out.write("sigma_slope", o.msckf.ground.sigma_slope, "rad, the ground's tilt against the robot's");
  out.write("sigma_curvature", o.msckf.ground.sigma_curvature, "1/m, the ground's curvature");
  out.write("estimate_offset", o.msckf.ground.estimate_offset,
            "estimate the ground's height in the odometer frame (z_O_ground) instead of taking T_I_O's as exact");
  out.write("offset_sigma_m", o.msckf.ground.offset_sigma_m, "m, prior sigma of z_O_ground (from 0)");
  out.write("offset_walk_m_per_sqrt_s", o.msckf.ground.offset_walk_m_per_sqrt_s, "m/sqrt(s), random walk of z_O_ground");
  out.endSection();
  out.endSection();
  out.beginSection("odometry");
  out.write("z_per_sqrt_m", o.odometry.noise.z_per_sqrt_m, "m/sqrt(m), terrain roughness");
  out.write("roll_pitch_per_sqrt_m", o.odometry.noise.roll_pitch_per_sqrt_m, "rad/sqrt(m), terrain roughness");
  out.write("chi2_multiplier", o.odometry.chi2_multiplier);
  out.write("max_sample_gap_s", o.sampling.wheel_max_gap_s, "s, wheel spacing above which an interval is skipped; 0 = from the data");
  out.write("max_sample_gap_spacings", o.sampling.wheel_gap_spacings, "median wheel spacings above which an interval is skipped");
  out.write("release_xi_after_rejections", o.odometry.release_xi_after_rejections,
            "consecutive rejections before xi is released (terrain change); 0 = never");
  out.write("xi_release_sigma", o.odometry.xi_release_sigma, "added to xi's sigma on a terrain change");
  out.write("denoised_xi_jacobian", o.odometry.denoised_xi_jacobian,
            "d/dxi at constant speeds turning by the clones' yaw, not at the noisy ones");
  out.write("common_mode_bias_compensation", o.odometry.common_mode_bias_compensation,
            "remove the update's first-order bias from the mean-speed noise in d/dxi");
  out.write("yaw_target_bias_compensation", o.odometry.yaw_target_bias_compensation,
            "remove the update's first-order bias from the clones' yaw error in d/dxi");
  out.beginSection("xi_step");
  const XiStepDetectorOptions& x = o.odometry.xi_step;
  out.write("window_s", x.window_s, "s, window of the terrain-step detector on the planar rows; 0 = off");
  out.write("blocks", x.blocks, "time blocks of the window, each must show the xi shift");
  out.write("min_block_z", x.min_block_z, "least standardized score of a block along the shift");
  out.write("probability", x.probability, "chi-square probability of the window statistic");
  out.write("huber", x.huber, "sigmas of the whitened planar residual above which an interval is down-weighted");
  out.write("inflation_scale", x.inflation_scale,
            "on a step xi's variance grows by (scale * shift)^2, at most xi_release_sigma^2; 0 = by xi_release_sigma^2");
  out.write("alphas_only", x.alphas_only, "test and inflate only the alphas' shift");
  out.write("min_shift_z", x.min_shift_z, "only the components of the shift this many of their sigmas from zero are inflated");
  out.endSection();
  out.endSection();
  out.beginSection("imu_gap");
  out.write("max_gap_s", o.sampling.imu_max_gap_s, "s, IMU sample spacing above which readings count as missing; 0 = from the data");
  out.write("max_gap_spacings", o.sampling.imu_gap_spacings, "median IMU spacings above which readings count as missing");
  out.write("sigma_gyro", o.propagation.gap.sigma_gyro, "rad/s, deviation of the rate from the bridged reading");
  out.write("sigma_accel", o.propagation.gap.sigma_accel, "m/s^2, deviation of the specific force from the bridged reading");
  out.write("roll_pitch_per_sqrt_m", o.imu_gap.odometry_roll_pitch_per_sqrt_m,
            "rad/sqrt(m), least odometry roll/pitch roughness over a gap");
  out.write("manifold", o.imu_gap.manifold, "ground-manifold update on clones over a gap");
  out.endSection();
  out.beginSection("health");
  out.write("divergence_recovery", o.divergence.enabled, "repair the state when it leaves what the wheels allow");
  out.write("divergence_speed_abs_m_s", o.divergence.speed_abs_m_s, "m/s, filter vs wheel speed, absolute part");
  out.write("divergence_speed_rel", o.divergence.speed_rel, "filter vs wheel speed, share of the wheel speed");
  out.write("divergence_keyframes", o.divergence.speed_keyframes, "consecutive keyframes off before a recovery");
  out.write("jump_abs_m", o.divergence.jump_abs_m, "m the estimate may move beyond the wheels' distance between keyframes");
  out.write("jump_rel", o.divergence.jump_rel, "the same as a share of the wheels' distance (the larger applies)");
  out.write("divergence_rejection_streak", o.divergence.rejection_streak,
            "consecutive rejected wheel intervals reported as an event (no repair); 0 = never");
  out.write("max_gyro_rad_s", o.sample_range.max_gyro_rad_s, "rad/s per axis; beyond: the sample is dropped");
  out.write("max_accel_m_s2", o.sample_range.max_accel_m_s2, "m/s^2 per axis; beyond: the sample is dropped");
  out.write("max_wheel_speed_m_s", o.sample_range.max_wheel_speed_m_s, "m/s per track; beyond: the sample is dropped");
  out.write("max_gyro_spike_rad_s", o.sample_range.max_gyro_spike_rad_s,
            "rad/s per axis; a one-sample gyro spike beyond it is interpolated away; 0 = off");
  out.endSection();
  out.beginSection("initialization");
  const InitializerOptions& n = o.initialization;
  out.write("sigma_roll_pitch_rad", n.sigma_roll_pitch, "rad, tilt from the mean specific force");
  out.write("sigma_velocity_still", n.sigma_velocity_still, "m/s, start at rest");
  out.write("sigma_velocity_moving", n.sigma_velocity_moving, "m/s, start in motion (velocity from the wheels)");
  out.write("sigma_gyro_bias_still", n.sigma_gyro_bias_still, "rad/s, start at rest (bias = mean gyro)");
  out.write("sigma_gyro_bias_moving", n.sigma_gyro_bias_moving, "rad/s, start in motion (bias taken as 0)");
  out.write("sigma_accel_bias", n.sigma_accel_bias, "m/s^2");
  out.endSection();
  out.beginSection("zupt");
  out.write("sigma_velocity", o.zupt.sigma_velocity, "m/s");
  out.write("sigma_gyro", o.zupt.sigma_gyro, "rad/s");
  out.write("gate_probability", o.zupt.gate_probability,
            "chi-square probability (6 dof) above which a still update is a divergence");
  out.write("still_window_s", o.still_window_s, "s");
  out.write("max_wheel_speed", o.initialization.still.max_wheel_speed, "m/s");
  out.write("max_gyro_deviation", o.initialization.still.max_gyro_norm,
            "rad/s, least limit of one gyro reading's deviation from the window mean");
  out.write("max_gyro_std", o.initialization.still.max_gyro_std, "rad/s, least limit of the per-axis gyro std");
  out.write("noise_factor", o.initialization.still.noise_factor, "std limits in white-noise sigmas per sample");
  out.write("spike_factor", o.initialization.still.spike_factor, "single-reading limit in white-noise sigmas");
  out.write("max_accel_std", o.initialization.still.max_accel_std, "m/s^2, least limit of the std of |a_m|");
  out.write("recent_s", o.initialization.still.recent_s, "s, trailing part of the window that must be still too; 0 = off");
  out.endSection();
  out.beginSection("manifold");
  out.write("enabled", o.manifold.enabled, "ground-manifold pseudo-measurements");
  out.write("sigma_position_m", o.manifold.sigma_position_m, "m, height above the surface");
  out.write("sigma_normal_rad", o.manifold.sigma_normal_rad, "rad, z axis against the normal");
  out.write("reanchor_distance_m", o.manifold.reanchor_distance_m, "m");
  out.write("prior_slope_from_attitude", o.manifold.prior_slope_from_attitude);
  out.write("prior_sigma_curvature", o.manifold.prior_sigma_curvature, "1/m");
  out.write("prior_sigma_slope", o.manifold.prior_sigma_slope, "-");
  out.write("prior_sigma_offset_m", o.manifold.prior_sigma_offset_m, "m");
  out.write("chi2_multiplier", o.manifold.chi2_multiplier);
  out.write("remove_global_xy_yaw", o.manifold.remove_global_xy_yaw);
  out.write("reset_after_gated", o.manifold.reset_after_gated, "consecutive gated clones before m restarts, 0 = never");
  out.write("release_on_terrain_change", o.manifold.release_on_terrain_change,
            "a gated clone is retried with m's covariance inflated by its prior");
  out.write("random_walk_per_sqrt_m", o.manifold.sigma_rw_per_sqrt_m, "[a1 a2 a3 b1 b2 c] per sqrt(m) driven");
  out.write("random_walk_per_sqrt_s", o.manifold.sigma_rw_per_sqrt_s, "[a1 a2 a3 b1 b2 c] per sqrt(s)");
  out.beginSection("adaptive_walk");
  const ManifoldAdaptiveWalkOptions& aw = o.manifold.adaptive_walk;
  out.write("enabled", aw.enabled, "scale the a, b walk by the innovations (docs/ground_manifold.md)");
  out.write("window", aw.window, "clones in the windowed innovation statistic");
  out.write("noise_position_m", aw.noise_position_m, "m, roughness the test assumes (height)");
  out.write("noise_normal_rad", aw.noise_normal_rad, "rad, roughness the test assumes (tilt)");
  out.write("threshold", aw.threshold, "windowed mean per row above which the terrain counts as changing");
  out.write("hold_m", aw.hold_m, "m driven at full walk after the last exceedance");
  out.write("min_scale", aw.min_scale, "scale of the a, b walk sigmas on plane-like ground, (0, 1]");
  out.endSection();
  out.endSection();
  out.beginSection("degeneracy");
  out.write("window_s", o.kinematics.degeneracy_window_s, "s");
  out.write("min_excitation", o.kinematics.degeneracy_min_excitation, "signal-to-noise energy of the least excited xi direction, 1 = noise only");
  out.write("hold_xi", o.kinematics.hold_xi_when_degenerate, "hold xi's random walk while degenerate");
  out.endSection();
  out.beginSection("camera_time_offset");
  out.write("estimate", o.camera_time_offset.estimate, "estimate t_d, the offset beyond camera.time_offset_s, online");
  out.write("sigma_s", o.camera_time_offset.sigma_s, "s, prior sigma of t_d");
  out.write("max_abs_s", o.camera_time_offset.max_abs_s, "s, |t_d| beyond this is reset to 0");
  out.write("rate_window_s", o.camera_time_offset.rate_window_s,
            "s, the capture Jacobian's body rate is the mean gyro over this window around the key; 0 = one reading");
  out.endSection();
}

void applyRobotConfig(const RobotConfig& robot, EstimatorOptions& o) {
  ImuNoise& n = o.propagation.noise;
  n.sigma_gyro = robot.imu.gyroscope_noise_density;
  n.sigma_accel = robot.imu.accelerometer_noise_density;
  n.sigma_gyro_bias = robot.imu.gyroscope_random_walk;
  n.sigma_accel_bias = robot.imu.accelerometer_random_walk;
  o.propagation.gravity_magnitude = robot.imu.gravity_magnitude;
  o.sampling.imu_rate_hz = robot.imu.rate_hz;
  o.sampling.wheel_rate_hz = robot.wheels.rate_hz;
  o.initialization.gravity = robot.imu.gravity_magnitude;
  o.initialization.still.gyro_noise_density = robot.imu.gyroscope_noise_density;
  o.initialization.still.accel_noise_density = robot.imu.accelerometer_noise_density;
  o.propagation.sigma_xi_rw = robot.kinematics.xi_random_walk;
  o.odometry.noise.speed_density = robot.wheels.speed_noise_density;
  o.kinematics.xi_prior = robot.kinematics.xi_prior;
  o.kinematics.xi_prior_sigma = robot.kinematics.xi_prior_sigma;
  o.kinematics.track_width_m = robot.kinematics.track_width;
  o.msckf.pixel_sigma = robot.camera.pixel_noise_sigma;
}

Calibration calibrationFromRobot(const RobotConfig& robot) {
  Calibration c;
  c.T_I_O = robot.T_I_O;
  c.T_I_C = robot.camera.T_I_C;
  c.camera = makeCamera(robot.camera.intrinsics);
  return c;
}

}  // namespace skidvio
