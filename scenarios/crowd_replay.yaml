# A segment of real crowd: 35 s of the UCY zara01 sidewalk (../shared/data/pedestrians, see its
# SOURCE.md) replayed around the robot, which walks along the sidewalk against and with the
# flow. Replayed people follow their recorded paths and do not react to the robot, so this
# scenario measures safety (collisions, clearance) and task, not disturbance. The recording
# covers x = -0.5 to 15.2 here, and the robot's route reaches beyond it at both ends: people
# walk into the recording for 10 s before their first sample and out of it for 5 s after their
# last (walk_in, walk_out), so that none appears next to the robot. With 5 s of walking in,
# people entering behind the robot while it waited near its start appeared 4-9 m from it,
# inside the LiDAR's ~10 m detection range, and full perception tracked them at under 3 m. The recording's
# walking direction (its +y) becomes +x here, and the sidewalk's centre line y = 0.
# The street scene is built around where the recorded people walk: the shop fronts' face at
# y = 4.2 with recessed doorways, lamp posts along the kerb at y = -4; in this window, under the
# suite's offsets, no person comes within 0.3 m of either. Without them the LiDAR would see
# only floor and people, and no odometry could tell where the robot is. The window starts when
# the nearest person is 10 m from the robot (7 m under the suite's time shifts): the robot's
# perception starts with an empty map and needs a second or two before it sees anyone (with
# full perception the robot stands for those, pipeline.perception_warm_up, docs/pipeline.md).
# The run lasts 5 s longer than the recorded window: those still in the scene walk out
# (walk_out) and nobody new comes. The duration is the robot's time limit, set as in the other
# navigation scenarios: 2 s warm-up, 18 m at 0.8 m/s is 22.5 s, and the rest (15.5 s, the median
# of the 11-20 s that those give their one to three people) is for up to 20 encounters. It was
# set so after the 35 s of the window left 2 of 20 seeds 0.3-0.6 m short, waiting beside a goal
# that lies 1-1.3 m from a lane walked every 3 s; they reach it by 35.6 s, once nobody new comes.
# With the recording running on to a 42 s limit (window [106, 148]) 2-5 of 20 end short: a robot
# that keeps out of every walker's 1.2 m steps onto such a goal only in a long enough gap, and
# in a crowd that keeps coming it may wait until the limit (docs/benchmark.md).
# Needs the shared data folder next to the checkout: without it the scenario does not load
# (and `stepaside bench` skips it with a message).
name: crowd_replay
description: Robot walking along a sidewalk through 35 s of recorded crowd (UCY zara01), and 5 s as it walks out
duration: 40.0
seed: 1
controller: waypoints
robot:
  start: [-1.5, 0.0, 0.0]
  task: {goal: [16.5, 0.0, 0.0]}
world:
  boxes:
    - {center: [-6.5, 4.8, 2.0], size: [15.0, 1.2, 4.0]}   # shop fronts, face at y = 4.2
    - {center: [5.35, 4.8, 2.0], size: [6.3, 1.2, 4.0]}
    - {center: [12.6, 4.8, 2.0], size: [5.8, 1.2, 4.0]}
    - {center: [24.35, 4.8, 2.0], size: [15.3, 1.2, 4.0]}
    - {center: [1.6, 5.4, 2.0], size: [1.6, 0.4, 4.0]}     # doorways, 1.2 m wide and 1 m deep
    - {center: [9.1, 5.4, 2.0], size: [1.6, 0.4, 4.0]}
    - {center: [16.1, 5.4, 2.0], size: [1.6, 0.4, 4.0]}
  cylinders:                                               # lamp posts
    - {center: [-10.0, -4.0], radius: 0.12, height: 4.0}
    - {center: [3.0, -4.0], radius: 0.12, height: 4.0}
    - {center: [7.0, -4.0], radius: 0.12, height: 4.0}
    - {center: [11.0, -4.0], radius: 0.12, height: 4.0}
    - {center: [15.0, -4.0], radius: 0.12, height: 4.0}
    - {center: [19.0, -4.0], radius: 0.12, height: 4.0}
    - {center: [23.0, -4.0], radius: 0.12, height: 4.0}
sensor: {model: mid360}
humans:
  - {replay: ../../shared/data/pedestrians/zara01/obsmat.txt, frame_period: 0.04, rotation: -1.5707963,
     offset: [-5.5, -1.6], window: [106.0, 141.0],
     walk_in: 10.0, walk_out: 5.0}
