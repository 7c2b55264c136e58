# skidvio config TEMPLATE for a Clearpath Husky A200. Copy it, then replace
# every value marked FILL IN with your robot's calibration. Check the result with
#   skidvio check-config my_husky.yaml
# Every key is described, with unit, default and range, in docs/config.md.
# Frames (DESIGN.md sec. 1): I = IMU, C = camera (x right, y down, z forward),
# O = robot base (x forward, y left, z up, on the ground at the robot centre).
# Converting a Husky bag: docs/bag_import.md and config/bag_import/husky.yaml.

imu:
  rate_hz: 50                               # Hz. FILL IN: your IMU topic's rate (the stock UM6/UM7 publishes ~50-100 Hz)
  # FILL IN from Kalibr's imu.yaml (same key names) or an Allan-variance
  # analysis of a few hours at rest. The values below are MEMS placeholders
  # (the BMI160 figures of config/jackal.yaml): replace them.
  gyroscope_noise_density: 1.2217e-4        # rad/s/sqrt(Hz)
  gyroscope_random_walk: 2.0e-5             # rad/s^2/sqrt(Hz)
  accelerometer_noise_density: 1.7652e-3    # m/s^2/sqrt(Hz)
  accelerometer_random_walk: 3.0e-3         # m/s^3/sqrt(Hz)
  gravity_magnitude: 9.81                   # m/s^2 (local gravity, 9.78-9.83)

wheels:
  # Track speeds in m/s (wheel angular rate times the nominal wheel radius).
  rate_hz: 50                               # Hz: husky_control publishes joint_states and odom at 50 Hz
  speed_noise_density: 5.0e-3               # m/s/sqrt(Hz); per-sample sigma = this * sqrt(rate_hz)

kinematics:
  # Husky A200: wheel_separation 0.555 m, wheel radius 0.1651 m
  # (Clearpath's A200 controller config; the ROS1 husky_description URDF puts
  # the wheel centres 0.5708 m apart).
  track_width: 0.555                        # m, geometric track (wheel centre to wheel centre)
  wheel_radius: 0.1651                      # m, Husky 13" wheel radius (informational)
  # Skid-steering slips: husky_control's diff_drive_controller uses
  # wheel_separation_multiplier 1.875, i.e. an effective track of
  # 1.875 * 0.555 = 1.0406 m, so Y_l = -Y_r ~ 0.5203 m. The filter refines
  # xi online; if you have estimated xi on your terrain before, put it here.
  xi_prior: [0.0, 0.5203, -0.5203, 1.0, 1.0]  # [X_v m, Y_l m, Y_r m, alpha_l, alpha_r]
  xi_prior_sigma: [0.05, 0.15, 0.15, 0.10, 0.10]   # [m, m, m, -, -]
  xi_random_walk: [1.0e-3, 2.0e-3, 2.0e-3, 4.0e-3, 4.0e-3]  # [m/sqrt(s) x3, 1/sqrt(s) x2]

camera:
  # FILL IN from Kalibr's camchain-imucam.yaml (cam0): copy camera_model,
  # distortion_model, intrinsics, distortion_coeffs, resolution and T_cam_imu
  # as they are (do not copy rostopic, cam_overlaps or timeshift_cam_imu).
  camera_model: pinhole                     # only pinhole
  distortion_model: radtan                  # radtan | equidistant (Kalibr's equi accepted)
  intrinsics: [380.0, 380.0, 319.5, 199.5]  # [fu, fv, pu, pv] px. FILL IN
  distortion_coeffs: [0.0, 0.0, 0.0, 0.0]   # radtan [k1, k2, p1, p2] / equidistant [k1, k2, k3, k4]. FILL IN
  resolution: [640, 400]                    # [width, height] px. FILL IN
  # p_C = T_cam_imu * p_I (Kalibr's convention). FILL IN. The placeholder:
  # camera looking forward, axes as a forward camera on an IMU whose x is
  # forward and z up, 0.30 m ahead of and 0.25 m above the IMU.
  T_cam_imu:                                # 4x4, rotation (-) and translation (m)
    - [0.0, -1.0,  0.0,  0.0]
    - [0.0,  0.0, -1.0,  0.25]
    - [1.0,  0.0,  0.0, -0.30]
    - [0.0,  0.0,  0.0,  1.0]
  rate_hz: 10                               # Hz. FILL IN: your camera's frame rate
  pixel_noise_sigma: 1.0                    # px, feature measurement noise

# Robot base frame O in the IMU frame: p_I = T_I_O * p_O. FILL IN: from your
# URDF or a tape measure: the last column is the position of the ground point
# under the robot centre, in IMU axes, m. The placeholder: IMU axes along the
# robot's, 0.19 m ahead of the centre and 0.2813 m above the ground (the
# stock imu_link position: 0.149 m above base_link, which is 0.1651 - 0.0328
# = 0.1323 m above the ground). Check your bag's IMU frame_id: the stock
# URDF mounts imu_link turned (rpy 0, -pi/2, pi); see docs/bag_import.md.
T_I_O:                                      # 4x4, rotation (-) and translation (m)
  - [1.0, 0.0, 0.0, -0.19]
  - [0.0, 1.0, 0.0,  0.0]
  - [0.0, 0.0, 1.0, -0.2813]
  - [0.0, 0.0, 0.0,  1.0]

dataset:
  timestamp_policy: drop                    # drop (count and warn) | error
