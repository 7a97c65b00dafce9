# stepaside hall: 14 m x 12 m, 0.2 m walls, centred on the origin, 1.2 m door on the east wall
image: hall.pgm
resolution: 0.05
origin: [-7.0, -6.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
