# NIST-style symmetric stepfield, flat layout: random post heights, mirror-symmetric.
kind: terrain
description: "NIST stepfield, flat layout"
type: stepfield
layout: flat
unit_m: 0.15
height_unit_m: 0.10
columns: 12
rows: 12
max_units: 3
distance_m: 1.0
