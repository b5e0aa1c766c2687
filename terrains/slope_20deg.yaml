kind: terrain
description: "a 20 deg incline over 3 m"
type: slope
inclination_deg: 20
length_m: 3.0
distance_m: 1.0
