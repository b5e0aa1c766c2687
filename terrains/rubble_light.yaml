# Scattered small debris of concrete (the default 2400 kg/m^3): the pieces weigh a few kg, below
# the default loose_max_mass_kg of 10, so (nearly) all of it is loose and gets pushed aside.
kind: terrain
description: "light rubble: 15% cover, small pieces"
type: rubble
density: 0.15
size_min_m: 0.08
size_max_m: 0.25
height_min_m: 0.02
height_max_m: 0.08
tilt_max_deg: 15
length_m: 4.0
field_width_m: 3.0
distance_m: 1.0
