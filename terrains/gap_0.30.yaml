kind: terrain
description: "a 0.30 m wide, 0.50 m deep trench"
type: gap
gap_m: 0.30
depth_m: 0.50
distance_m: 1.5
far_length_m: 2.0
