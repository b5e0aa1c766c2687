# Driving off a 0.30 m ledge: the robot starts on top.
kind: terrain
description: "0.30 m drop"
type: step
height_m: 0.30
distance_m: 1.5
direction: down
