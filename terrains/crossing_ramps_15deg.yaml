# NIST crossing ramps: alternating 15 deg pitch and roll wedges.
kind: terrain
description: "NIST crossing ramps, 15 deg"
type: crossing_ramps
angle_deg: 15
cell_m: 0.6
columns: 6
rows: 4
distance_m: 1.0
