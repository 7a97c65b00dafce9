# A short scene for the tests (the simulator, the report in Chromium, run.mcap): the robot
# trots across the hall while two people cross its way; people (social force) react to the
# robot, and the robot reacts to them with `--controller proactive` (its own `waypoints` walks
# blind). Runs in a few seconds.
name: demo
description: Robot crossing a hall while two people cross its way
duration: 20.0
seed: 1
controller: waypoints
world:
  map: maps/hall.yaml
  wall_height: 2.5
  ceiling: 2.5            # indoors: the LiDAR sees a ceiling
  cylinders: [{center: [-3.0, 3.5], radius: 0.3, height: 2.5}]
  boxes: [{center: [3.5, -4.0, 0.4], size: [1.2, 0.8, 0.8], yaw: 0.3}]
robot:
  start: [-5.0, -1.0, 0.0]
  task: {goal: [5.0, -1.0, 0.0]}
sensor: {model: mid360}
humans:
  - {model: social_force, start: [5.5, 0.0], goal: [-6.0, -1.5], speed: 1.3, start_time: 1.0}
  - {model: social_force, start: [0.5, 5.5], goal: [-0.5, -5.5], speed: 1.2, start_time: 3.0, height: 1.65}
