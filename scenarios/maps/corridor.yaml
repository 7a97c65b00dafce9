# stepaside corridor: 26 m x 2.2 m clear, 0.2 m walls, centre line y = 0, x from -2 to 24
image: corridor.pgm
resolution: 0.05
origin: [-2.0, -1.3, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
