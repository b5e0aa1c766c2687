# Map source 'lidar' (src/sensors/map_source.hpp): where perception's point cloud comes from.
kind: map_source
type: lidar
