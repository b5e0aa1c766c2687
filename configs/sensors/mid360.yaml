# The mid360 LiDAR preset. Any field of src/sensors/lidar_config.hpp may be overridden here
# (units in the key names; degrees only in keys ending in _deg). The mount pose comes from the
# robot's URDF (lidar_link), not from this file.
kind: lidar
preset: mid360
