# Medium rubble of concrete (the default 2400 kg/m^3): about three quarters of the pieces weigh at
# most 10 kg (the default loose_max_mass_kg) and are loose, the larger ones are static.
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
