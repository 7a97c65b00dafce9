# LIO stress test: the robot trots a zig-zag through the static hall at 1.4 m/s with hard
# heading corrections (yaw rates up to 4 rad/s), a stronger gait (larger roll, pitch and a faster step)
# and hard foot impacts (15 m/s^2 jolts). No people: every error is the odometry's.
name: aggressive_trot
description: Static hall, fast zig-zag trot with sharp turns and foot-impact jolts; no people
duration: 40.0
seed: 1
controller: waypoints
world:
  map: maps/hall.yaml
  wall_height: 2.5
  ceiling: 2.5            # indoors: the LiDAR sees a ceiling
  cylinders:
    - {center: [-3.0, 3.5], radius: 0.3, height: 2.5}
    - {center: [3.0, 3.5], radius: 0.3, height: 2.5}
  boxes:
    - {center: [0.0, 0.0, 0.5], size: [1.0, 1.0, 1.0], yaw: 0.4}
    - {center: [3.5, -4.0, 0.4], size: [1.2, 0.8, 0.8], yaw: 0.3}
    - {center: [-4.5, -3.5, 0.6], size: [0.6, 2.0, 1.2], yaw: 0.0}
robot:
  start: [-4.0, 0.0, 0.0]
  task: {stay: true}
  path: [[-2.0, -2.5], [-1.0, 2.0], [1.5, -2.5], [2.5, 2.0], [4.5, -1.0], [2.0, 2.8], [-1.5, -2.8], [-4.0, 0.0]]
  loop_path: true
  gait: {frequency: 3.0, roll_amp_deg: 5.0, pitch_amp_deg: 6.0, impact_accel: 15.0, impact_width: 0.01}
sensor: {model: mid360}
waypoints: {speed: 1.4, heading_gain: 4.0, lookahead: 0.4}
