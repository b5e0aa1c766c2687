# A collapsed-structure pile: dense, large pieces of concrete that stack, resting wedged on each
# other at up to 30 deg; most are heavier than 10 kg (static), about one in seven is loose.
kind: terrain
description: "heavy rubble: 55% cover, large tilted pieces"
type: rubble
density: 0.55
size_min_m: 0.15
size_max_m: 0.60
height_min_m: 0.05
height_max_m: 0.25
tilt_max_deg: 30
slab_weight: 2.0
length_m: 4.0
field_width_m: 3.0
distance_m: 1.0
