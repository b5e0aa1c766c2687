# configs/suites/paper_robustness_lidar.yaml with a LiDAR that measures ranges exactly (no range
# noise; otherwise OS0-64). Beside it, it separates what the accumulated map's roughness does to
# the paper's controller from what the occlusions and the sparse rings do: on the oblique step
# the order of the front flippers (RF before LF, Fig. 11) holds here and with the oracle map,
# and tips with the OS0-64's 1.5 cm of range noise (src/sensors/README.md).
kind: suite
include: paper_robustness_lidar.yaml
name: paper_robustness_lidar_noise_free
sensor: {lidar: {range_noise_stddev_m: 0.0}}
