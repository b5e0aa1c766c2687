# configs/suites/paper_robustness.yaml with the accumulated LiDAR map instead of the oracle,
# sensor and accumulation as configs/suites/paper_lidar.yaml explains (mast 0.19 m, 10 s).
kind: suite
include: paper_robustness.yaml
name: paper_robustness_lidar
sensor: {lidar: {preset: os0-64, mount_offset_m: [0, 0, 0.19]}}
map_source: {type: lidar_accumulated, accumulation: {horizon_s: 10}}
