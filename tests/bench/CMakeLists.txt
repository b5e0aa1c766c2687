# Google Benchmark programs, one folder per layer (tests/bench/<layer>/). They report numbers
# and ratios measured in the same run; no speed target is ever asserted in a unit test.
# `crawlbench_bench_all` builds them all.
add_custom_target(crawlbench_bench_all)
foreach(layer core terrain robot sim sensors perception control harness report app)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()
