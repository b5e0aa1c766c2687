# Kanazawa et al. 2025 §5.1.1: stairs with 0.20 m risers at 45 deg (so 0.20 m treads), climbed
# to a top landing. The paper does not give the number of steps; 8 risers (1.6 m) here.
kind: terrain
description: "paper: stairs, 0.20 m risers at 45 deg, up to a landing"
type: stairs
riser_m: 0.20
inclination_deg: 45
count: 8
distance_m: 1.5
landing_m: 2.0
direction: up
