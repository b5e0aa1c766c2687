kind: terrain
description: "10 m of level ground (baseline, odometry, speed checks)"
type: flat
length_m: 10.0
