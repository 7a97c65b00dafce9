# A person who does not yield: a scripted walker comes down the corridor straight at the robot
# and reacts to nothing. A robot that keeps driving for its goal collides or blocks; one that
# steps aside lets the person pass.
name: non_yielding
description: Robot walking a corridor to a goal, a person walking straight at it who does not yield
duration: 42.0          # 2 s warm-up (pipeline.perception_warm_up), then 18 m at 0.8 m/s is 23 s; the rest is for letting the person pass, as in the other corridor scenarios
seed: 1
controller: waypoints
world:
  map: maps/corridor.yaml
  wall_height: 2.5
  ceiling: 2.5            # indoors: the LiDAR sees a ceiling
robot:
  start: [0.0, 0.0, 0.0]
  task: {goal: [18.0, 0.0, 0.0]}
sensor: {model: mid360}
humans:
  - {model: scripted, start: [21.0, 0.0], goal: [-1.5, 0.0], speed: 1.2, start_time: 1.0}
