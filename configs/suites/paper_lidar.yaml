# The paper's five experiments (configs/suites/paper.yaml) with the map built from the robot's
# own LiDAR (Embree) instead of the oracle: one OS0-64 on a 0.19 m mast above the URDF's
# lidar_link (0.25 m above the chassis top, 0.42 m above flat ground), scans fused over 10 s
# with ideal odometry. Why both (measured, seed 1; src/sensors/README.md, "Closed loop"):
# - Mount. At the URDF's lidar_link (0.06 m above the chassis) the body hides the ground
#   within ~0.97 m ahead and ~0.75 m beside the robot: on flat ground the controller's map
#   (+-0.8 x +-0.4 m) held no cell with data, only the riser of a step ahead was seen, and
#   traversing mode never engaged. The mast is the mount the coverage study chose as best
#   (tests/sensors/coverage_study.cpp).
# - Horizon. Under and behind the body the ground is seen only while it is >= 0.43 m ahead of
#   the centre; the centre cell (Eq. 15's mode test) was last seen ~2.2 s earlier at 0.2 m/s,
#   the rear flippers' ground 3-5 s earlier. With 2 s the centre cell had no data, Eq. 15
#   read driving, and the rear flippers held their targets. With 10 s the map has data in
#   every cell after the first 3 s and the traversing stretches match the oracle's.
# The paper itself assumes a dense, occlusion-free cloud (Section 3) and does not give a
# sensor, mount or accumulation; its authors' simulation (crawler_gazebo) publishes a point
# cloud made from the Gazebo models, i.e. what our oracle map source is.
kind: suite
include: paper.yaml
name: paper_lidar
sensor: {lidar: {preset: os0-64, mount_offset_m: [0, 0, 0.19]}}
map_source: {type: lidar_accumulated, accumulation: {horizon_s: 10}}
