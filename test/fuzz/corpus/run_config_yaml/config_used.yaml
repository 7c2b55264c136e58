# skidvio effective configuration (key reference: docs/config.md)
imu:
  rate_hz: 200  # Hz
  gyroscope_noise_density: 0.00012217  # rad/s/sqrt(Hz)
  gyroscope_random_walk: 2e-05  # rad/s^2/sqrt(Hz)
  accelerometer_noise_density: 0.0017652  # m/s^2/sqrt(Hz)
  accelerometer_random_walk: 0.003  # m/s^3/sqrt(Hz)
  gravity_magnitude: 9.81  # m/s^2
wheels:
  rate_hz: 100  # Hz
  speed_noise_density: 0.005  # m/s/sqrt(Hz); per sample: this * sqrt(rate_hz) m/s
  time_offset_s: 0  # s, added to wheel stamps to put them on the IMU clock
kinematics:
  track_width: 0.376  # m
  wheel_radius: 0.098  # m (informational)
  xi_prior: [0, 0.282, -0.282, 1, 1]  # [X_v m, Y_l m, Y_r m, alpha_l, alpha_r]
  xi_prior_sigma: [0.05, 0.1, 0.1, 0.1, 0.1]  # [m, m, m, -, -]
  xi_random_walk: [0.001, 0.002, 0.002, 0.001, 0.001]  # [m/sqrt(s) x3, 1/sqrt(s) x2]
camera:
  camera_model: pinhole
  distortion_model: radtan  # radtan | equidistant
  intrinsics: [380, 380, 319.5, 199.5]  # [fu, fv, pu, pv] px
  distortion_coeffs: [-0.12, 0.02, 0.0001, -5e-05]  # [k1, k2, p1, p2]
  resolution: [640, 400]  # [width, height] px
  T_cam_imu:  # Kalibr: maps IMU-frame points into the camera frame, m
    - [0, -1, 0, 0]
    - [0, 0, -1, 0.1]
    - [1, 0, 0, -0.2]
    - [0, 0, 0, 1]
  rate_hz: 10  # Hz
  pixel_noise_sigma: 1  # px
  time_offset_s: 0  # s, added to frame stamps to put them on the IMU clock (Kalibr timeshift_cam_imu)
T_I_O:  # odometer (robot base) frame in the IMU frame, m
  - [1, 0, 0, -0.05]
  - [0, 1, 0, 0]
  - [0, 0, 1, -0.2]
  - [0, 0, 0, 1]
dataset:
  timestamp_policy: drop  # drop (count and warn) | error: a sample not after the previous one
filter:
  mode: xi  # xi | ordinary | ordinary-b
  max_clones: 20  # clones in the window
  use_camera: true
  use_wheels: true
  use_zupt: true
  use_fej: true
  track_width_sigma: 0.1  # m, prior sigma of b in ordinary-b
  init_window_s: 1  # s
  camera_timeout_s: 0.5  # s without frames before wheel-inertial keyframes
  keyframe:
    min_translation_m: 0.2  # m
    min_rotation_deg: 3  # deg
    max_interval_s: 1  # s, while moving
    min_interval_s: 0.05  # s
    max_still_interval_s: 30  # s, one keyframe this often when parked
  msckf:
    max_features: 40  # per update
    min_observations: 3
    chi2_multiplier: 1
    min_depth_m: 0.1  # m
    max_depth_m: 60  # m
    max_depth_to_baseline: 40  # depth / largest baseline
    max_reprojection_error: 0.02  # normalized units (px / f)
    fej_max_discrepancy_sigma: 0  # pixel sigmas between first-estimate and current projections above which a track drops FEJ, 0 = no check
    fej_reset_correction_m: 0  # m: clones corrected more get their first estimate moved, nullspace kept; < 0 = never, 0 = always
  odometry:
    z_per_sqrt_m: 0.01  # m/sqrt(m), terrain roughness
    roll_pitch_per_sqrt_m: 0.005  # rad/sqrt(m), terrain roughness
    chi2_multiplier: 1
    max_sample_gap_s: 0  # s, wheel spacing above which an interval is skipped; 0 = from the data
    max_sample_gap_spacings: 10  # median wheel spacings above which an interval is skipped
    release_xi_after_rejections: 2  # consecutive rejections before xi is released (terrain change); 0 = never
    xi_release_sigma: [0.02, 0.05, 0.05, 0.05, 0.05]  # added to xi's sigma on a terrain change
    denoised_xi_jacobian: true  # d/dxi at constant speeds turning by the clones' yaw, not at the noisy ones
    common_mode_bias_compensation: true  # remove the update's first-order bias from the mean-speed noise in d/dxi
    xi_step:
      window_s: 0  # s, window of the terrain-step detector on the planar rows; 0 = off
      blocks: 3  # time blocks of the window, each must show the xi shift
      min_block_z: 2  # least standardized score of a block along the shift
      probability: 0.999  # chi-square probability of the window statistic
      huber: 3  # sigmas of the whitened planar residual above which an interval is down-weighted
      inflation_scale: 2  # on a step xi's variance grows by (scale * shift)^2, at most xi_release_sigma^2; 0 = by xi_release_sigma^2
      alphas_only: true  # test and inflate only the alphas' shift
      min_shift_z: 3  # only the components of the shift this many of their sigmas from zero are inflated
  imu_gap:
    max_gap_s: 0  # s, IMU sample spacing above which readings count as missing; 0 = from the data
    max_gap_spacings: 5  # median IMU spacings above which readings count as missing
    sigma_gyro: 0.5  # rad/s, deviation of the rate from the bridged reading
    sigma_accel: 2  # m/s^2, deviation of the specific force from the bridged reading
    roll_pitch_per_sqrt_m: 0.02  # rad/sqrt(m), least odometry roll/pitch roughness over a gap
    manifold: false  # ground-manifold update on clones over a gap
  health:
    divergence_recovery: true  # repair the state when it leaves what the wheels allow
    divergence_speed_abs_m_s: 0.5  # m/s, filter vs wheel speed, absolute part
    divergence_speed_rel: 0.5  # filter vs wheel speed, share of the wheel speed
    divergence_keyframes: 3  # consecutive keyframes off before a recovery
    jump_abs_m: 0.5  # m the estimate may move beyond the wheels' distance between keyframes
    jump_rel: 1  # the same as a share of the wheels' distance (the larger applies)
    divergence_rejection_streak: 15  # consecutive rejected wheel intervals reported as an event (no repair); 0 = never
    max_gyro_rad_s: 10  # rad/s per axis; beyond: the sample is dropped
    max_accel_m_s2: 100  # m/s^2 per axis; beyond: the sample is dropped
    max_wheel_speed_m_s: 10  # m/s per track; beyond: the sample is dropped
  initialization:
    sigma_roll_pitch_rad: 0.01  # rad, tilt from the mean specific force
    sigma_velocity_still: 0.01  # m/s, start at rest
    sigma_velocity_moving: 0.1  # m/s, start in motion (velocity from the wheels)
    sigma_gyro_bias_still: 0.002  # rad/s, start at rest (bias = mean gyro)
    sigma_gyro_bias_moving: 0.005  # rad/s, start in motion (bias taken as 0)
    sigma_accel_bias: 0.05  # m/s^2
  zupt:
    sigma_velocity: 0.005  # m/s
    sigma_gyro: 0.005  # rad/s
    still_window_s: 0.5  # s
    max_wheel_speed: 0.02  # m/s
    max_gyro_deviation: 0.1  # rad/s, least limit of one gyro reading's deviation from the window mean
    max_gyro_std: 0.03  # rad/s, least limit of the per-axis gyro std
    noise_factor: 3  # std limits in white-noise sigmas per sample
    spike_factor: 6  # single-reading limit in white-noise sigmas
    max_accel_std: 0.1  # m/s^2, least limit of the std of |a_m|
    recent_s: 0.1  # s, trailing part of the window that must be still too; 0 = off
  manifold:
    enabled: true  # ground-manifold pseudo-measurements
    sigma_position_m: 0.02  # m, height above the surface
    sigma_normal_rad: 0.02  # rad, z axis against the normal
    reanchor_distance_m: 2  # m
    prior_slope_from_attitude: true
    prior_sigma_curvature: 0.05  # 1/m
    prior_sigma_slope: 0.1  # -
    prior_sigma_offset_m: 0.05  # m
    chi2_multiplier: 1
    remove_global_xy_yaw: true
    reset_after_gated: 0  # consecutive gated clones before m restarts, 0 = never
    release_on_terrain_change: true  # a gated clone is retried with m's covariance inflated by its prior
    random_walk_per_sqrt_m: [0, 0, 0, 0, 0, 0]  # [a1 a2 a3 b1 b2 c] per sqrt(m) driven
    random_walk_per_sqrt_s: [0.01, 0.01, 0.01, 0.01, 0.01, 0.01]  # [a1 a2 a3 b1 b2 c] per sqrt(s)
    adaptive_walk:
      enabled: true  # scale the a, b walk by the innovations (docs/ground_manifold.md)
      window: 20  # clones in the windowed innovation statistic
      noise_position_m: 0.002  # m, roughness the test assumes (height)
      noise_normal_rad: 0.002  # rad, roughness the test assumes (tilt)
      threshold: 1  # windowed mean per row above which the terrain counts as changing
      hold_m: 20  # m driven at full walk after the last exceedance
      min_scale: 0.001  # scale of the a, b walk sigmas on plane-like ground, (0, 1]
  degeneracy:
    window_s: 10  # s
    min_excitation: 10  # signal-to-noise energy of the least excited xi direction, 1 = noise only
    hold_xi: false  # hold xi's random walk while degenerate
frontend:
  num_features: 150  # tracked + new features per keyframe
  fast_threshold: 20  # grey levels
  fast_min_threshold: 8  # grey levels, second pass when corners are scarce
  grid_rows: 5
  grid_cols: 8
  min_distance_px: 15  # px
  border_px: 8  # px
  klt_window_px: 15  # px, odd
  klt_pyramid_levels: 4  # levels above the full image
  klt_max_iterations: 30  # per level
  klt_epsilon: 0.01  # px
  fb_threshold_px: 0.5  # px, forward-backward error
  klt_predict_rotation: true  # initial flow from the gyro rotation
  ransac_model: essential  # essential | fundamental | none
  ransac_threshold_px: 1  # px
  ransac_confidence: 0.999
  equalization: none  # none | global | clahe
  clahe_clip_limit: 3
  clahe_tile_size: 8  # tiles per side
  mask_path: ""  # mask image path; empty: no mask
estimator: filter  # filter | ba (docs/ba.md)
ba:
  window_keyframes: 15  # keyframes in the sliding window
  max_iterations: 10  # Levenberg-Marquardt iterations per keyframe
  sparse_schur: true  # sparse (true) or dense Cholesky of the reduced camera system
  reprojection_loss: huber  # none | huber | cauchy
  reprojection_loss_px: 1  # px
  odometry_loss: huber  # none | huber | cauchy
  odometry_loss_sigma: 3  # sigmas of the whitened residual
  xi_walk_loss: huber  # none | huber | cauchy
  xi_walk_loss_sigma: 3  # sigmas of the whitened xi walk
  odometry_floor_sigma: 0.001  # m and rad, added to every component of the odometry covariance
  landmark_bearing: false  # estimate the host bearing too ([alpha, beta, rho]), not rho alone
  min_observations: 3  # keyframe observations before a track is a landmark
  max_reprojection_error_px: 4  # px; larger errors are removed after a solve
  relinearize_gyro_bias: 0.002  # rad/s
  relinearize_accel_bias: 0.02  # m/s^2
  relinearize_xi: 0.001  # max |xi - xi_lin| before an odometry factor is re-preintegrated
  prior_fej: true  # keep the prior's linearization points (FEJ)
  covariance: true  # newest keyframe's pose and xi covariance after every solve
