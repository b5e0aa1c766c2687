# configs/suites/paper_robustness.yaml with the accumulated LiDAR map instead of the oracle.
kind: suite
include: paper_robustness.yaml
name: paper_robustness_lidar
map_source: {type: lidar_accumulated}
