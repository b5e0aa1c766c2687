# Kanazawa et al. 2025 §5.1.2: a 0.30 m step approached at 45 deg. yaw_deg turns the edge about
# +z; -45 turns it clockwise seen from above, so the robot's RIGHT side (-y) meets it first and
# the right-front flipper (RF) must rise first, as in the paper's Figure 11. The edge crosses
# the path (y = 0) 2 m ahead.
kind: terrain
description: "paper: 0.30 m step with its edge at 45 deg, right side first"
type: step
height_m: 0.30
distance_m: 2.0
yaw_deg: -45
length_m: 2.0
direction: up
