# skidvio import-bag options for robot_localization's test/test1.bag, a real
# Clearpath Husky A200 (../shared/data/husky_rl_test1.bag and its README):
#   skidvio import-bag husky_rl_test1.bag --out husky_rl_test1 \
#       --config config/husky_rl_test1.yaml \
#       --import-config config/bag_import/husky_rl_test1.yaml
# Every key is described in docs/bag_import.md.
topics:
  imu: /imu/data                            # sensor_msgs/Imu, UM6, frame imu_link, 30 Hz (rosbag info)
  # The controller's odometry (diff_drive_controller), 10 Hz. The bag has no
  # joint_states; /odometry/filtered would be robot_localization's fused
  # output (IMU inside), never wheel odometry.
  wheels: /husky_velocity_controller/odom
  camera: none                              # the bag has no camera
  gps: /fix                                 # sensor_msgs/NavSatFix, 2.5 Hz, the reference

imu:
  # The messages are in imu_link, which is the config's IMU frame I itself
  # (config/husky_rl_test1.yaml's T_I_O is imu_link <- base_link), so no
  # rotation: R_I_M is the identity.
  frame_id: imu_link

wheels:
  # nav_msgs/Odometry gives the body twist (v, w); it is split into track
  # speeds with the controller's own effective separation, so that the
  # split inverts what the controller computed: husky_control's
  # wheel_separation_multiplier 1.875 times the URDF's wheel separation
  # 0.5708 m (config/husky_rl_test1.yaml kinematics.track_width).
  track_width_multiplier: 1.875

time:
  stamp: header                             # header.stamp is set by both drivers
