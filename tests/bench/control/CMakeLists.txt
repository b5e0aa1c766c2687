crawlbench_benchmark(control_bench SOURCES control_bench.cpp DEPS crawlbench::control)
add_dependencies(crawlbench_bench_all control_bench)
crawlbench_benchmark(controller_api_bench SOURCES controller_api_bench.cpp DEPS crawlbench::hosting)
add_dependencies(controller_api_bench leveling_plugin_module)
target_compile_definitions(controller_api_bench PRIVATE
  LEVELING_PLUGIN="$<TARGET_FILE:leveling_plugin_module>"
  LEVELING_PY="${PROJECT_SOURCE_DIR}/tests/examples/external/leveling_controller.py")
add_dependencies(crawlbench_bench_all controller_api_bench)
