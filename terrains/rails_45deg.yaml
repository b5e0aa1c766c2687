kind: terrain
description: "three 0.10 m rails crossing the path at 45 deg"
type: rails
height_m: 0.10
rail_width_m: 0.08
angle_deg: 45
count: 3
spacing_m: 1.0
distance_m: 1.5
