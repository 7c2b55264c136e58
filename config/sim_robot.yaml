# skidvio config: the built-in simulated robot, modelled on the paper's
# Clearpath Jackal (200 Hz Bosch BMI160 IMU, 100 Hz wheel odometry, 10 Hz
# 640x400 global-shutter camera looking forward).
# Every key is described, with unit, default and range, in docs/config.md.
# Frames (DESIGN.md sec. 1): I = IMU, C = camera (x right, y down, z forward),
# O = robot base (x forward, y left, z up, on the ground at the robot centre).
# Here the IMU is mounted with its axes along the robot's, 0.05 m ahead of the
# centre and 0.20 m above the ground; the camera at the front, 0.30 m up.

imu:
  rate_hz: 200                              # Hz
  # BMI160 datasheet: gyro output noise 0.007 deg/s/sqrt(Hz) = 1.2217e-4 rad/s/sqrt(Hz)
  gyroscope_noise_density: 1.2217e-4        # rad/s/sqrt(Hz), continuous-time white noise
  # bias instability is not in the datasheet; a typical MEMS figure
  gyroscope_random_walk: 2.0e-5             # rad/s^2/sqrt(Hz), gyro bias random walk
  # BMI160 datasheet: accel noise 180 ug/sqrt(Hz) = 180e-6 * 9.80665 m/s^2/sqrt(Hz)
  accelerometer_noise_density: 1.7652e-3    # m/s^2/sqrt(Hz), continuous-time white noise
  accelerometer_random_walk: 3.0e-3         # m/s^3/sqrt(Hz), accel bias random walk
  gravity_magnitude: 9.81                   # m/s^2

wheels:
  rate_hz: 100                              # Hz, left/right track speeds
  # per-sample sigma = 5e-3 * sqrt(100) = 0.05 m/s
  speed_noise_density: 5.0e-3               # m/s/sqrt(Hz), continuous-time white noise

kinematics:
  track_width: 0.376                        # m, geometric distance between left and right wheels
  wheel_radius: 0.098                       # m, informational (speeds are given in m/s)
  # xi = [X_v, Y_l, Y_r, alpha_l, alpha_r]: ICR of the body along x and the
  # left/right track ICRs along y (m, in O), and the track speed scales (-).
  # Skid-steering: the effective track is ~1.5x the geometric one.
  xi_prior: [0.0, 0.282, -0.282, 1.0, 1.0]  # [m, m, m, -, -]
  xi_prior_sigma: [0.05, 0.10, 0.10, 0.10, 0.10]   # [m, m, m, -, -], 1-sigma of the prior
  xi_random_walk: [1.0e-3, 2.0e-3, 2.0e-3, 4.0e-3, 4.0e-3]  # [m/sqrt(s) x3, 1/sqrt(s) x2]

camera:                                     # Kalibr camchain.yaml fields
  camera_model: pinhole                     # only pinhole
  distortion_model: radtan                  # radtan | equidistant (Kalibr's equi accepted)
  intrinsics: [380.0, 380.0, 319.5, 199.5]  # [fu, fv, pu, pv] px (about 80 deg horizontal field of view)
  distortion_coeffs: [-0.12, 0.02, 1.0e-4, -5.0e-5]  # radtan [k1, k2, p1, p2]
  resolution: [640, 400]                    # [width, height] px
  # Kalibr's T_cam_imu maps IMU points into the camera: p_C = T_cam_imu * p_I.
  # Camera z = robot forward (IMU x), camera x = robot right (-IMU y),
  # camera y = down (-IMU z); the camera sits 0.20 m ahead of and 0.10 m
  # above the IMU, so the IMU origin is at [0, 0.10, -0.20] in C.
  T_cam_imu:                                # 4x4, rotation (-) and translation (m)
    - [0.0, -1.0,  0.0,  0.0]
    - [0.0,  0.0, -1.0,  0.10]
    - [1.0,  0.0,  0.0, -0.20]
    - [0.0,  0.0,  0.0,  1.0]
  rate_hz: 10                               # Hz
  pixel_noise_sigma: 1.0                    # px, feature measurement noise (u and v)

# Odometer frame O in the IMU frame: p_I = T_I_O * p_O. The IMU is 0.05 m
# ahead of and 0.20 m above O, axes aligned, so O's origin is at
# [-0.05, 0, -0.20] in I.
T_I_O:                                      # 4x4, rotation (-) and translation (m)
  - [1.0, 0.0, 0.0, -0.05]
  - [0.0, 1.0, 0.0,  0.0]
  - [0.0, 0.0, 1.0, -0.20]
  - [0.0, 0.0, 0.0,  1.0]

dataset:
  timestamp_policy: drop                    # drop (count and warn) | error, for non-increasing timestamps
