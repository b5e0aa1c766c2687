# Medium rubble of wood (600 kg/m^3): nearly every piece weighs at most 10 kg and is loose, so
# the robot pushes the debris around; only the very largest (up to ~14 kg) would be static.
kind: terrain
description: "medium rubble of wood, loose pieces"
type: rubble
density: 0.30
material_density_kg_m3: 600
loose_max_mass_kg: 10
length_m: 4.0
field_width_m: 3.0
distance_m: 1.0
