kind: terrain
description: "rough ground: smooth noise, 0.10 m amplitude, 0.5 m wavelength"
type: random_heightfield
noise: smooth
amplitude_m: 0.10
wavelength_m: 0.5
cell_m: 0.05
length_m: 4.0
field_width_m: 3.0
distance_m: 1.0
