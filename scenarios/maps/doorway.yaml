# stepaside doorway: two rooms of 5.9 m x 8 m clear on either side of a 0.2 m wall at x = 0 with
# a 1.0 m doorway (y from -0.5 to 0.5); outer walls 0.2 m, centred on the origin
image: doorway.pgm
resolution: 0.05
origin: [-6.2, -4.2, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
