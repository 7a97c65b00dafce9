# Paper experiment 1 (Fig. 9): the robot stands in a hall with no task; one person walks
# straight at it. With `passive` the person has to walk around the robot.
name: stationary_single
description: Robot standing in a hall, one person approaching head-on
duration: 20.0
seed: 1
world:
  map: maps/hall.yaml
  wall_height: 2.5
  ceiling: 2.5            # indoors: the LiDAR sees a ceiling
  cylinders: [{center: [-3.0, 3.5], radius: 0.3, height: 2.5}]
robot:
  start: [0.0, 0.0, 0.0]
  task: {stay: true}
sensor: {model: mid360}
humans:
  - {model: social_force, start: [6.0, 0.1], goal: [-6.3, 0.1], speed: 1.3, start_time: 2.0}
