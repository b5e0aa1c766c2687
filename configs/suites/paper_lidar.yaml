# The paper's five experiments (configs/suites/paper.yaml) with the map built from LiDAR scans
# fused over 2 s with ideal odometry (configs/sensors/map_lidar_accumulated.yaml) instead of
# the oracle: what a robot with one OS0-64 on top of its body sees.
kind: suite
include: paper.yaml
name: paper_lidar
map_source: {type: lidar_accumulated}
