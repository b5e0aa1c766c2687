# One folder per layer of DESIGN.md, in dependency order: each layer uses only those before it.
#   core                 units, frames, RNG streams, errors, strict YAML reading
#   api                  the public controller API header (installed; plugins build on it)
#   terrain, robot       pure geometry and models (no Bullet, no Embree)
#   sim, sensors         the Bullet world and belt model; the Embree LiDAR and the IMU
#   perception, control  the controller stack: sees only what a real robot sees
#   harness              suites, Monte Carlo trials, scheduler, metrics, statistics, outputs
#   report               pictures, replays and the HTML report of a results folder
#   app                  the crawlbench command line
foreach(layer core api terrain robot sim sensors perception control harness report app)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()
