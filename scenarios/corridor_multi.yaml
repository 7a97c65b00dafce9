# Paper experiment 4: the robot walks the corridor toward a goal; several people come the other
# way, one of them a little behind the other two.
name: corridor_multi
description: Robot walking a corridor to a goal, three people coming the other way
duration: 47.0          # 2 s warm-up (pipeline.perception_warm_up), then 20 m at 0.8 m/s is 25 s; the rest is for letting three people pass in a 2.2 m corridor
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
  - {model: social_force, start: [22.0, 0.45], goal: [-1.5, 0.45], speed: 1.3, start_time: 1.0}
  - {model: social_force, start: [23.0, -0.4], goal: [-1.5, -0.4], speed: 1.2, start_time: 1.5, height: 1.65}
  - {model: social_force, start: [23.0, 0.1], goal: [-1.5, 0.1], speed: 1.4, start_time: 6.0, height: 1.85}
