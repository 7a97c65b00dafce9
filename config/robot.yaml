# stepaside node on a Go1-class robot with a Livox MID360 (livox_ros_driver2) over ROS 2.
# Every key is optional (the default is used); `stepaside node --config config/robot.yaml`.
# Topics are absolute ROS names; DDS carries them as rt/<name>. See docs/ros2.md.
domain_id: -1                 # -1: ROS_DOMAIN_ID (0 when unset)

lidar_topic: /livox/lidar
lidar_format: livox_custom    # the MID360 launch file's xfer_format 1; pointcloud2 for xfer_format 0
lidar_qos: sensor_data        # best effort: matches the driver's reliable publisher too
imu_topic: /livox/imu
imu_qos: sensor_data
imu_queue_depth: 400          # samples kept for the node (2 s at 200 Hz): the odometry needs every one
imu_accel_in_g: true          # the Livox driver publishes linear_acceleration in g
odometry_topic: /odom         # the robot's own odometry (e.g. unitree_ros), the pose with perception truth (full ignores it); "" for none
odometry_qos: sensor_data
goal_topic: /goal_pose        # RViz "2D Goal Pose", Foxglove's publish panel

cmd_vel_topic: /cmd_vel
odometry_out_topic: /stepaside/odom
markers_topic: /stepaside/tracks
avoidance_point_topic: /stepaside/avoidance_point
state_topic: /stepaside/state

map_frame: odom               # the frame of every pose: the odometry's (truth), or the LIO's, starting at initial_pose (full)
base_frame: base_link
control_rate: 10.0
clock: sensor
sync_timeout: 0.1             # s of sensor time a cycle waits for the LiDAR frame (and IMU or odometry) of its period
sensor_silence_timeout: 0.5   # s of wall time with no sensor message at all: zero twist until data returns
map: ""                       # a map_server YAML of the known map, relative to this file
initial_pose: []              # [x, y, z, yaw] of the base in map_frame at the first LiDAR frame (full perception starts its odometry there); [] = none

pipeline:
  perception: full            # pose, people and obstacles from the LiDAR and IMU alone (the method); `truth`: the pose from odometry_topic and no people, so it navigates but never yields
  strategy: proactive
