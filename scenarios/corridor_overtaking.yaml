# A person overtaking the robot from behind in the corridor: the robot walks toward its goal and
# a faster person comes up from behind and passes it.
name: corridor_overtaking
description: Robot walking a corridor to a goal, a faster person overtaking it from behind
duration: 30.0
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
  # starts 1.5 m behind the robot's start once the robot is ~2 m ahead; at 1.5 m/s against the
  # robot's 0.8 m/s it catches up about 5 s later, near x = 8
  - {model: social_force, start: [-1.5, 0.1], goal: [23.5, 0.1], speed: 1.5, start_time: 3.0}
