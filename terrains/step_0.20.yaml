# Kanazawa et al. 2025 §5.1.1: a 0.20 m step climbed straight on at 0.2 m/s, then driven off
# its far side (the block is 2 m deep, longer than the robot with flippers out, about 1.03 m).
kind: terrain
description: "paper: 0.20 m step, climbed up and driven off the far side"
type: step
height_m: 0.20
distance_m: 1.5
length_m: 2.0
direction: up
