# stepaside node as the DDS closed-loop test runs it: the simulator's PointCloud2 and IMU, and
# its true odometry as the robot's own (perception: truth), the corridor as the known map.
lidar_topic: /livox/lidar
lidar_format: pointcloud2
imu_topic: /livox/imu
imu_accel_in_g: false         # the scenario reports m/s^2 (imu.accel_in_g is false)
odometry_topic: /ground_truth/odom
map_frame: map
map: ../../scenarios/maps/corridor.yaml
pipeline:
  perception: truth
