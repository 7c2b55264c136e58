# skidvio effective configuration (key reference: docs/config.md).
# Loading this file gives the same values back.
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
