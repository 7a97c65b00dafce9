# The DDS closed-loop test (dds_closed_loop.sh): the paper's corridor, no people, a goal 8 m on.
name: corridor_dds
description: Robot walking 8 m down the corridor, driven over DDS by stepaside node
duration: 25.0
seed: 1
world:
  map: ../../scenarios/maps/corridor.yaml
  wall_height: 2.5
  ceiling: 2.5
robot:
  start: [0.0, 0.0, 0.0]
  task: {goal: [8.0, 0.0, 0.0]}
sensor: {model: mid360}
