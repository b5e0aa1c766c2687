# Kanazawa et al. 2025 §5.1.1: a 0.30 m step, climbed up and driven off the far side.
kind: terrain
description: "paper: 0.30 m step, climbed up and driven off the far side"
type: step
height_m: 0.30
distance_m: 1.5
length_m: 2.0
direction: up
