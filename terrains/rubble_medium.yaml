kind: terrain
description: "medium rubble: 30% cover"
type: rubble
density: 0.30
size_min_m: 0.10
size_max_m: 0.40
height_min_m: 0.03
height_max_m: 0.15
tilt_max_deg: 20
length_m: 4.0
field_width_m: 3.0
distance_m: 1.0
