# stepaside node on the robot's own sensors only (perception: full: LiDAR-inertial odometry,
# dynamic points, tracks), the way a MID360 driver publishes them (Livox CustomMsg, the IMU),
# the corridor as the known map; dds_closed_loop_full.sh runs it against `stepaside sim --dds`.
lidar_topic: /livox/lidar
lidar_format: livox_custom
imu_topic: /livox/imu
imu_accel_in_g: false         # the scenario reports m/s^2 (imu.accel_in_g is false)
map_frame: map
map: ../../scenarios/maps/corridor.yaml
pipeline:
  perception: full
