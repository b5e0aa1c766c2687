# Google Benchmark programs, one folder per layer (tests/bench/<layer>/). They report numbers
# and ratios measured in the same run; no speed target is ever asserted in a unit test.
# `crawlbench_bench_all` builds them all; `crawlbench bench` runs them through the manifest.
add_custom_target(crawlbench_bench_all)
foreach(layer core terrain robot sim sensors perception control hosting batch analysis study
              runner distributed report app)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()

# One "name<TAB>executable" line per program, read by `crawlbench bench`.
get_property(benchmark_targets GLOBAL PROPERTY CRAWLBENCH_BENCHMARK_TARGETS)
set(manifest_lines "")
foreach(target IN LISTS benchmark_targets)
  string(APPEND manifest_lines "${target}\t$<TARGET_FILE:${target}>\n")
endforeach()
file(GENERATE OUTPUT ${CRAWLBENCH_BENCHMARK_MANIFEST} CONTENT "${manifest_lines}")
