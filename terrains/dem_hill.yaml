# A small digital elevation model read from CSV (path relative to this file).
kind: terrain
description: "DEM: a 0.25 m hill from data/hill_dem.csv"
type: heightmap
file: data/hill_dem.csv
cell_m: 0.05
height_scale_m: 1.0
distance_m: 1.0
