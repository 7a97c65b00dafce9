# The scenario suite of `stepaside bench` (docs/benchmark.md): issue 7's scenarios, how each
# varies with the seed, and what each one is for in summary.md's acceptance section.
#
# Seeds: bench seed 1 runs every scenario exactly as its file is written (so it is
# `stepaside sim FILE --seed 1`); seeds 2, 3, ... draw the `randomise` ranges (uniform) from
# random streams derived from the seed, and the simulator's own streams use that seed too.
#   person_offset [x, y]     each walker's whole path shifted by a draw in [-x, x] x [-y, y], m
#   speed [lo, hi]           added to each walker's preferred speed, m/s
#   start_time [lo, hi]      added to each walker's start time (clamped at 0), s
#   robot_offset [x, y, yaw] the robot's start shifted within +-those, m, m, rad
#   replay_offset [x, y]     all replayed people shifted by one draw, m
#   replay_time [lo, hi]     one shift of the replayed people's clock, s
# Per scenario: `encounters` is the most avoid-resume cycles a controller should need (one per
# encounter); `head_on` applies the reaction-margin criterion (>= 1.5 s for a 1.3 m/s walker);
# `disturbance` counts it in the proactive / conventional / orca disturbance comparison (the
# paper's experiments); `non_yielding` is the person who does not yield.
# An `acceptance:` map may override the thresholds (AcceptanceConfig in src/eval/suite.hpp, docs/benchmark.md).
scenarios:
  # the paper's experiments
  - file: stationary_single.yaml
    encounters: 1
    head_on: true
    disturbance: true
    randomise: {person_offset: [0.5, 0.25], speed: [-0.15, 0.15], start_time: [0.0, 1.5]}
  - file: stationary_multi.yaml
    encounters: 3
    disturbance: true
    randomise: {person_offset: [0.5, 0.3], speed: [-0.15, 0.15], start_time: [0.0, 1.5]}
  - file: corridor_single.yaml
    encounters: 1
    head_on: true
    disturbance: true
    randomise: {person_offset: [0.5, 0.25], speed: [-0.15, 0.15], start_time: [0.0, 2.0],
                robot_offset: [0.3, 0.2, 0.05]}
  - file: corridor_multi.yaml
    encounters: 3
    disturbance: true
    randomise: {person_offset: [0.5, 0.1], speed: [-0.15, 0.15], start_time: [0.0, 1.5],
                robot_offset: [0.3, 0.2, 0.05]}
  # more situations
  - file: hall_crossing.yaml
    encounters: 1
    randomise: {person_offset: [0.5, 0.3], speed: [-0.15, 0.15], start_time: [-0.5, 1.0],
                robot_offset: [0.3, 0.3, 0.1]}
  - file: corridor_overtaking.yaml
    encounters: 1
    randomise: {person_offset: [0.3, 0.2], speed: [-0.15, 0.15], start_time: [-0.5, 1.0],
                robot_offset: [0.3, 0.2, 0.05]}
  - file: doorway.yaml
    encounters: 1
    # small lateral offsets: the person's waypoints frame a 1 m door
    randomise: {person_offset: [0.3, 0.1], speed: [-0.15, 0.15], start_time: [-0.5, 1.0],
                robot_offset: [0.3, 0.3, 0.1]}
  - file: non_yielding.yaml
    encounters: 1
    non_yielding: true
    randomise: {person_offset: [0.5, 0.2], speed: [-0.15, 0.15], start_time: [0.0, 1.5],
                robot_offset: [0.3, 0.2, 0.05]}
  - file: crowd_replay.yaml
    encounters: 20
    randomise: {replay_offset: [1.0, 0.5], replay_time: [-2.0, 2.0], robot_offset: [0.5, 0.5, 0.1]}
