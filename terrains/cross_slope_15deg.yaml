# A side slope: the surface rises towards +y (the robot's left), rolling it by about +15 deg.
kind: terrain
description: "a 15 deg cross slope over 3 m"
type: slope
cross_slope_deg: 15
length_m: 3.0
transition_m: 0.5
distance_m: 1.0
