# Map source 'oracle' (src/sensors/map_source.hpp): where perception's point cloud comes from.
kind: map_source
type: oracle
oracle:
  half_length_x_m: 1.2   # grid spans ±1.2 m along the heading (the controller crops at 1.2 m)
  half_width_y_m: 1.2
  resolution_m: 0.02     # half the controller's 0.04 m cell
