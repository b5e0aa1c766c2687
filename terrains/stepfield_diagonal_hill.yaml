kind: terrain
description: "NIST stepfield, diagonal hill (ridge) layout"
type: stepfield
layout: diagonal_hill
unit_m: 0.15
height_unit_m: 0.10
columns: 12
rows: 12
max_units: 4
distance_m: 1.0
