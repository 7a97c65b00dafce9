# IMU saturation: the robot trots the corridor with hard foot impacts, and the accelerometer's
# range is set to 2 g, so impacts clip it (Point-LIO drops saturated axes; a naive filter does not).
name: imu_saturation
description: Corridor walk with hard foot impacts beyond a 2 g accelerometer range
duration: 25.0
seed: 1
controller: waypoints
world:
  map: maps/corridor.yaml
  wall_height: 2.5
  ceiling: 2.5            # indoors: the LiDAR sees a ceiling
  boxes: [{center: [10.0, 0.8, 0.3], size: [0.5, 0.5, 0.6], yaw: 0.0}]
robot:
  start: [0.0, 0.0, 0.0]
  task: {goal: [20.0, 0.0, 0.0]}
  gait: {frequency: 3.0, impact_accel: 30.0, impact_width: 0.01, bounce: 0.02}
sensor: {model: mid360}
imu: {accel_range: 19.6}
