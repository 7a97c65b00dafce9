# Paper experiment 3 (Figs. 6 and 7): the robot walks a 2.2 m corridor toward a goal and one
# person comes the other way.
name: corridor_single
description: Robot walking a corridor to a goal, one person coming the other way
duration: 47.0          # 2 s warm-up (pipeline.perception_warm_up), then 20 m at 0.8 m/s is 25 s; the rest is for letting the person pass
seed: 1
controller: waypoints
world:
  map: maps/corridor.yaml
  wall_height: 2.5
  ceiling: 2.5            # indoors: the LiDAR sees a ceiling
robot:
  start: [0.0, 0.0, 0.0]
  task: {goal: [20.0, 0.0, 0.0]}
sensor: {model: mid360}
humans:
  - {model: social_force, start: [22.0, 0.15], goal: [-1.5, 0.15], speed: 1.3, start_time: 1.0}
