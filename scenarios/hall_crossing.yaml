# Open-hall crossing: the robot walks across the hall to a goal while a person crosses its way at
# 90 degrees, timed to reach the crossing point about when the robot does.
name: hall_crossing
description: Robot crossing the hall to a goal, one person crossing its way at right angles
duration: 27.0          # 2 s warm-up (pipeline.perception_warm_up), then 11 m at 0.8 m/s is 14 s; the rest is for letting the person cross
seed: 1
controller: waypoints
world:
  map: maps/hall.yaml
  wall_height: 2.5
  ceiling: 2.5            # indoors: the LiDAR sees a ceiling
  cylinders: [{center: [-3.0, 3.5], radius: 0.3, height: 2.5}]
robot:
  start: [-5.5, 0.0, 0.0]
  task: {goal: [5.5, 0.0, 0.0]}
sensor: {model: mid360}
humans:
  # at 1.2 m/s from y = -5.3 the person is at the robot's line 4.4 s after starting, when a robot
  # at its nominal 0.8 m/s that set off after its 2 s warm-up (pipeline.perception_warm_up) is
  # about 1 m short of the crossing point
  - {model: social_force, start: [0.5, -5.3], goal: [0.5, 5.3], speed: 1.2, start_time: 5.5}
