# Paper experiment 2 (Fig. 8b): the robot stands in a hall; several people pass close to it
# from different directions.
name: stationary_multi
description: Robot standing in a hall, three people approaching from different sides
duration: 25.0
seed: 1
world:
  map: maps/hall.yaml
  wall_height: 2.5
  ceiling: 2.5            # indoors: the LiDAR sees a ceiling
  cylinders: [{center: [-3.0, 3.5], radius: 0.3, height: 2.5}]
  boxes: [{center: [3.5, -4.0, 0.4], size: [1.2, 0.8, 0.8], yaw: 0.3}]
robot:
  start: [0.0, 0.0, 0.0]
  task: {stay: true}
sensor: {model: mid360}
humans:
  - {model: social_force, start: [6.0, 0.3], goal: [-6.3, 0.0], speed: 1.3, start_time: 2.0}
  - {model: social_force, start: [-1.0, 5.5], goal: [1.0, -5.5], speed: 1.1, start_time: 4.0, height: 1.65}
  - {model: social_force, start: [-6.0, -2.0], goal: [6.3, 1.5], speed: 1.4, start_time: 7.0, height: 1.85}
