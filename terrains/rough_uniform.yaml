kind: terrain
description: "rough ground: uniform noise up to 0.04 m on a 0.10 m grid"
type: random_heightfield
noise: uniform
amplitude_m: 0.04
cell_m: 0.10
length_m: 4.0
field_width_m: 3.0
distance_m: 1.0
