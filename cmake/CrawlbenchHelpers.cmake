# crawlbench_library(NAME SOURCES ... DEPS ...): one static library per layer of DESIGN.md.
function(crawlbench_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(crawlbench_${name} STATIC ${ARG_SOURCES})
  add_library(crawlbench::${name} ALIAS crawlbench_${name})
  target_include_directories(crawlbench_${name} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(crawlbench_${name} PUBLIC ${ARG_DEPS} PRIVATE crawlbench_options)
endfunction()

# crawlbench_test(NAME SOURCES ... [LABEL l] [TIMEOUT s] [SERIAL] DEPS ...): one line per test
# program; LABEL is unit, integration or slow. Tests find the repository's data through
# CRAWLBENCH_SOURCE_DIR.
function(crawlbench_test name)
  cmake_parse_arguments(ARG "SERIAL" "LABEL;TIMEOUT" "SOURCES;DEPS" ${ARGN})
  if(NOT ARG_LABEL)
    set(ARG_LABEL unit)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main
                                        crawlbench_options)
  # Helpers shared by tests of several layers: #include "common/...".
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    CRAWLBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CRAWLBENCH_BINARY="$<TARGET_FILE:crawlbench>")
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 600)
  endif()
  # Sanitized builds run slower; a test's TIMEOUT property wins over `ctest --timeout`.
  math(EXPR ARG_TIMEOUT "${ARG_TIMEOUT} * ${CRAWLBENCH_TEST_TIMEOUT_FACTOR}")
  # SERIAL: tests that time the machine run alone, not beside ctest -j's other tests.
  set(serial_property "")
  if(ARG_SERIAL)
    set(serial_property RUN_SERIAL TRUE)
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS ${ARG_LABEL} TIMEOUT ${ARG_TIMEOUT}
                       ${serial_property} DISCOVERY_TIMEOUT 60)
endfunction()

# crawlbench_benchmark(NAME SOURCES ... DEPS ...): a Google Benchmark program under tests/bench.
function(crawlbench_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} benchmark::benchmark crawlbench_options)
  target_compile_definitions(${name} PRIVATE CRAWLBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # `crawlbench bench` finds the programs through the manifest tests/bench writes.
  set_property(GLOBAL APPEND PROPERTY CRAWLBENCH_BENCHMARK_TARGETS ${name})
endfunction()
