# A person overtaking the robot from behind in the corridor: the robot walks toward its goal and
# a faster person comes up from behind and passes it.
name: corridor_overtaking
description: Robot walking a corridor to a goal, a faster person overtaking it from behind
duration: 37.0          # 2 s warm-up (pipeline.perception_warm_up), then 18 m at 0.8 m/s is 23 s; the rest is for stepping aside and letting the person pass
seed: 1
controller: waypoints
world:
  map: maps/corridor.yaml
  wall_height: 2.5
  ceiling: 2.5            # indoors: the LiDAR sees a ceiling
robot:
  start: [0.5, 0.0, 0.0]
  task: {goal: [18.5, 0.0, 0.0]}
sensor: {model: mid360}
humans:
  # stands 1.9 m behind the robot's start, by the corridor's end wall (x = -2): outside the
  # robot's 1.2 m conflict radius also with the suite's offsets of both, so the only encounter
  # is the overtaking. Sets off once the robot, which stands for its 2 s warm-up
  # (pipeline.perception_warm_up), is ~2 m ahead; at 1.5 m/s against the robot's 0.8 m/s it
  # catches up about 6 s later, near x = 8
  - {model: social_force, start: [-1.4, 0.1], goal: [23.5, 0.1], speed: 1.5, start_time: 5.0}
