# skidvio import-bag and skidvio_ros options for the bags `skidvio export-bag`
# writes by default (docs/bag_import.md "Writing a bag"), e.g. a simulated
# dataset played into the node (docs/ros.md):
#   skidvio export-bag data --out data.bag --time-shift-s 1000
#   skidvio import-bag data.bag --out back --config data/config.yaml \
#       --import-config config/bag_import/sim.yaml
# Every key is described in docs/bag_import.md.
topics:
  imu: /imu/data                  # sensor_msgs/Imu
  wheels: /joint_states           # sensor_msgs/JointState, one joint per side
  camera: /camera/image_raw       # sensor_msgs/Image (--compressed: CompressedImage)
  gps: none                       # not exported
imu:
  frame_id: imu_link              # the messages are in the config's IMU frame I
wheels:
  left_joints: [left_wheel]
  right_joints: [right_wheel]
  # wheel_radius: kinematics.wheel_radius of the robot config (export and import alike)
time:
  stamp: header
