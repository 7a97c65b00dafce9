# Perception false-positive test: nothing moves but the robot, which trots a loop around the
# hall for 60 s. Every dynamic detection here is a false one.
name: static_trot
description: Static hall, the robot trots a loop for 60 s; no people
duration: 60.0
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
  path: [[-2.0, -2.0], [3.0, -2.0], [4.5, 0.0], [3.0, 2.0], [-2.0, 2.0], [-4.0, 0.0]]
  loop_path: true
sensor: {model: mid360}
