# skidvio import-bag options for a Clearpath Husky A200 (ROS1, husky_control):
#   skidvio import-bag run.bag --out run --config config/husky.yaml \
#       --import-config config/bag_import/husky.yaml
# Every key is described in docs/bag_import.md. Topics left out are detected
# by message type; `skidvio import-bag run.bag --list` shows what a bag has.
topics:
  imu: /imu/data                            # sensor_msgs/Imu (FILL IN if your IMU driver publishes elsewhere)
  wheels: /joint_states                     # sensor_msgs/JointState from husky_joint_publisher, 50 Hz
  # camera: /camera/image_raw               # FILL IN: your camera topic (Image or CompressedImage), or none
  # gps: /navsat/fix                        # sensor_msgs/NavSatFix, if a GPS is fitted

imu:
  # The frame_id of the IMU frame I of your robot config (Kalibr's IMU).
  # Messages in another frame are rotated by R_I_M (w_I = R_I_M w_M); with
  # frame_id unset every message is taken as being in I.
  # frame_id: imu_link
  # R_I_M: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]

wheels:
  # husky_velocity_controller's wheels (control.yaml left_wheel/right_wheel).
  left_joints: [front_left_wheel, rear_left_wheel]
  right_joints: [front_right_wheel, rear_right_wheel]
  # wheel_radius: 0.1651                    # m; default: kinematics.wheel_radius of --config
  # Only for wheels from nav_msgs/Odometry (/husky_velocity_controller/odom):
  # b_eff = wheel_separation_multiplier (1.875 in husky_control) times the
  # robot config's kinematics.track_width (0.555 m in config/husky.yaml).
  # If your controller took its separation from the ROS1 URDF (0.5708 m),
  # set effective_track_width: 1.07025 instead.
  track_width_multiplier: 1.875

time:
  stamp: header                             # header (bag time when the stamp is zero) | bag
