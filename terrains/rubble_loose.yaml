# Medium rubble where a third of the pieces are loose and move when pushed.
kind: terrain
description: "medium rubble with loose pieces"
type: rubble
density: 0.30
loose_fraction: 0.33
material_density_kg_m3: 700
length_m: 4.0
field_width_m: 3.0
distance_m: 1.0
