# A doorway: the robot must pass a 1 m door (maps/doorway.yaml) to reach its goal in the next
# room while a person comes through it the other way. There is room for only one at a time.
name: doorway
description: Robot passing a 1 m doorway while a person comes through it the other way
duration: 27.0          # 2 s warm-up (pipeline.perception_warm_up), then 9 m at 0.8 m/s is 11 s; the rest is for letting the person through
seed: 1
controller: waypoints
world:
  map: maps/doorway.yaml
  wall_height: 2.5
  ceiling: 2.5            # indoors: the LiDAR sees a ceiling
robot:
  start: [-4.5, 0.0, 0.0]
  task: {goal: [4.5, 0.0, 0.0]}
sensor: {model: mid360}
humans:
  # through the door's centre; at 1.2 m/s the person reaches it 4.2 s after starting, when the
  # robot at 0.8 m/s, which set off after its 2 s warm-up (pipeline.perception_warm_up), is
  # about 1 m short of it
  - {model: social_force, start: [5.0, 0.4], waypoints: [[1.0, 0.0], [-1.0, 0.0]], goal: [-5.0, -2.5], speed: 1.2,
     start_time: 3.5}
# The wall force acts away from the nearest wall cell only. On the door's centre line both jambs
# are equally near, so it points straight back at the walker, and with the default range (0.2 m)
# it balances the pull to the goal 0.3 m before the door: the walker would stand there forever.
# A shorter range lets people through a 1 m door as they pass through real ones.
social_force: {obstacle_sigma: 0.1}
