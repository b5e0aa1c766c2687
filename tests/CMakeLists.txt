# Tests mirror src/ one to one: src/<layer>/foo.cpp is tested by tests/<layer>/foo_test.cpp.
# Labels: unit (fast, no physics), integration (a few seconds of physics or a CLI run),
# slow (studies; opt-in with `ctest -L slow`). The default run (README) excludes slow.
# tests/fuzz: the fuzz targets' bodies, run on their seeds and regression inputs (unit).
foreach(layer core terrain robot sim sensors perception control hosting batch analysis study
              runner distributed report app architecture fuzz)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()
if(CRAWLBENCH_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
