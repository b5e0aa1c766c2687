# configs/suites/paper.yaml with the imu_leveling baseline controller instead of kanazawa2025.
kind: suite
include: paper.yaml
name: paper_imu_leveling
controller: imu_leveling
