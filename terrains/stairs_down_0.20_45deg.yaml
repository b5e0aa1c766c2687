# The paper's stairs taken downwards: the robot starts on the top landing.
kind: terrain
description: "stairs down, 0.20 m risers at 45 deg"
type: stairs
riser_m: 0.20
inclination_deg: 45
count: 8
distance_m: 1.5
landing_m: 2.0
direction: down
