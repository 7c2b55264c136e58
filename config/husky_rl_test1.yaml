# skidvio config for robot_localization's test/test1.bag: a real Clearpath
# Husky A200 with a CH Robotics UM6 IMU, driving outdoors with no camera
# (../shared/data/husky_rl_test1.bag and the README beside it). The whole run:
#   skidvio import-bag husky_rl_test1.bag --out husky_rl_test1 \
#       --config config/husky_rl_test1.yaml \
#       --import-config config/bag_import/husky_rl_test1.yaml
#   skidvio run --dataset husky_rl_test1 --config config/husky_rl_test1.yaml
# Each value says where it comes from: the husky_description URDF, the
# husky_control config, the UM6 datasheet, or `skidvio doctor` on the
# imported folder (docs/doctor.md). None was tuned against the bag's GPS.
# Frames (DESIGN.md sec. 1): I = IMU (here the bag's imu_link), O = robot
# base (x forward, y left, z up, on the ground at the robot centre).

imu:
  rate_hz: 30                               # Hz: doctor 30.0 (rosbag info: 11865 msgs over 395 s)
  # doctor: gyro white noise 4.4e-4 rad/s/sqrt(Hz) at the 10 s stop, 4.3e-3
  # (rms of the axes) in motion: the chassis' vibration. The filter
  # integrates in motion, so the in-motion figure is the honest one.
  gyroscope_noise_density: 4.3e-3           # rad/s/sqrt(Hz)
  gyroscope_random_walk: 5.0e-5             # rad/s^2/sqrt(Hz): not measurable in 395 s; a MEMS figure (2.5x the BMI160 default)
  # doctor: 8.5e-4 m/s^2/sqrt(Hz) at rest, 0.107 in motion (the same vibration).
  accelerometer_noise_density: 0.107        # m/s^2/sqrt(Hz)
  accelerometer_random_walk: 3.0e-3         # m/s^3/sqrt(Hz): a MEMS figure (the default)
  gravity_magnitude: 9.80                   # m/s^2: doctor, 9.799 at rest

wheels:
  # husky_velocity_controller publishes odom at 10 Hz here (rosbag info:
  # 3952 msgs over 395 s). The twist is the controller's estimate, smoothed.
  rate_hz: 10                               # Hz: doctor 10.1
  # Controller odometry, not raw encoders: smooth, but its error is
  # correlated over ~1 s; a white density this size keeps one 10 Hz sample
  # at 0.05 m/s (the same per-sample sigma as the simulated encoders).
  speed_noise_density: 1.6e-2               # m/s/sqrt(Hz); per sample: this * sqrt(10) = 0.05 m/s
  # doctor: the wheels' yaw rate lags the gyro's by 0.39 s (cross-correlation
  # 0.954; it matches a 1 s moving average of the gyro, 0.998: the
  # controller's smoothing). Added to the wheel stamps to put them on the
  # IMU's clock.
  time_offset_s: -0.39                      # s

kinematics:
  track_width: 0.5708                       # m: husky_description URDF, wheel centres 0.5708 m apart
  wheel_radius: 0.1651                      # m: husky_description URDF (informational; odom gives m/s)
  # The odometry was split into track speeds with the controller's effective
  # separation b_eff = 1.875 * 0.5708 = 1.0703 m (bag_import/husky_rl_test1.yaml),
  # so Y_l = -Y_r = b_eff / 2 reproduce the controller's own yaw rate.
  # doctor measures a gain of 0.958 against the gyro (effective track
  # 0.997 m rather than 1.041); within 5 %, so doctor leaves the prior, and
  # the filter estimates xi online from the controller's value.
  xi_prior: [0.0, 0.5351, -0.5351, 1.0, 1.0]        # [X_v m, Y_l m, Y_r m, alpha_l, alpha_r]
  xi_prior_sigma: [0.05, 0.10, 0.10, 0.10, 0.10]    # [m, m, m, -, -]: the defaults (docs/config.md)
  xi_random_walk: [1.0e-3, 2.0e-3, 2.0e-3, 4.0e-3, 4.0e-3]  # the defaults

# No camera in this bag: a placeholder camera (required by the schema, never
# used: filter.use_camera is false below).
camera:
  camera_model: pinhole
  distortion_model: radtan
  intrinsics: [380.0, 380.0, 319.5, 199.5]
  distortion_coeffs: [0.0, 0.0, 0.0, 0.0]
  resolution: [640, 400]
  T_cam_imu:
    - [1.0, 0.0, 0.0, 0.0]
    - [0.0, 1.0, 0.0, 0.0]
    - [0.0, 0.0, 1.0, 0.0]
    - [0.0, 0.0, 0.0, 1.0]
  rate_hz: 10

# The README (from the URDF): imu_link in base_link at (0, -0.3, 0.52) m with
# quaternion w,x,y,z = (0.5, 0.5, -0.5, -0.5), i.e. R_base_imu =
# [[0,0,-1],[-1,0,0],[0,1,0]] (at rest the accelerometer reads +9.8 along
# imu_link's y: up). base_link is ~0.13 m above the ground, so O's origin is
# (0, 0, -0.13) in base_link. T_I_O = T_base_imu^-1 * T_base_O:
# R_I_O = R_base_imu^T, p_I_O = R_I_O ((0, 0, -0.13) - (0, -0.3, 0.52)).
T_I_O:
  - [ 0.0, -1.0, 0.0, -0.30]
  - [ 0.0,  0.0, 1.0, -0.65]
  - [-1.0,  0.0, 0.0,  0.00]
  - [ 0.0,  0.0, 0.0,  1.0]

filter:
  use_camera: false                         # no camera in the bag
  manifold:
    # The ground manifold holds the base's z axis to a smooth quadric's
    # normal within 0.02 rad and its height within 2 cm. Here T_I_O is the
    # URDF's nominal mounting, which doctor finds 2.2 deg from gravity at the
    # stop, and the robot drives outdoors: neither holds. Off; the cost of
    # leaving it on is measured in docs/real_data.md.
    enabled: false
  initialization:
    # The bag starts in motion, so the gyro bias is not measured at the
    # start. doctor measured it at the 10 s stop: (-1.5, -3.0, -1.0)e-4 rad/s;
    # 2e-3 is 6x its size.
    sigma_gyro_bias_moving: 2.0e-3          # rad/s

dataset:
  timestamp_policy: drop
