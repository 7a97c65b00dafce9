# A segment of real crowd: 30 s of the UCY zara01 sidewalk (../shared/data/pedestrians, see its
# SOURCE.md) replayed around the robot, which walks along the sidewalk against and with the
# flow. Replayed people follow their recorded paths and do not react to the robot, so this
# scenario measures safety (collisions, clearance) and task, not disturbance. The recording's
# walking direction (its +y) becomes +x here, and the sidewalk's centre line y = 0.
# Needs the shared data folder next to the checkout: without it the scenario does not load
# (and `stepaside bench` skips it with a message).
name: crowd_replay
description: Robot walking along a sidewalk through 30 s of recorded crowd (UCY zara01)
duration: 30.0
seed: 1
controller: waypoints
robot:
  start: [-1.5, 0.0, 0.0]
  task: {goal: [16.5, 0.0, 0.0]}
sensor: {model: mid360}
humans:
  - {replay: ../../shared/data/pedestrians/zara01/obsmat.txt, frame_period: 0.04, rotation: -1.5707963,
     offset: [-5.5, -1.6], window: [110.0, 140.0]}
