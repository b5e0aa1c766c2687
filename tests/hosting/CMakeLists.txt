crawlbench_test(controller_factory_test SOURCES controller_factory_test.cpp DEPS crawlbench::hosting)

# The controller API: plugins (the example plugin built here as a module, plus one claiming
# another API version) and external processes.
add_library(leveling_plugin_module MODULE ${PROJECT_SOURCE_DIR}/tests/examples/plugin/leveling_plugin.cpp)
target_link_libraries(leveling_plugin_module PRIVATE crawlbench::controller_api crawlbench_options)
set_target_properties(leveling_plugin_module PROPERTIES CXX_VISIBILITY_PRESET hidden)
add_library(wrong_version_plugin MODULE plugins/wrong_version_plugin.cpp)
crawlbench_test(plugin_controller_test SOURCES plugin_controller_test.cpp DEPS crawlbench::hosting)
add_dependencies(plugin_controller_test leveling_plugin_module wrong_version_plugin)
target_compile_definitions(plugin_controller_test PRIVATE
  LEVELING_PLUGIN="$<TARGET_FILE:leveling_plugin_module>"
  WRONG_VERSION_PLUGIN="$<TARGET_FILE:wrong_version_plugin>")
crawlbench_test(external_controller_test SOURCES external_controller_test.cpp LABEL integration
  DEPS crawlbench::hosting)
# Acceptance: the example plugin built out of tree against `cmake --install` of this build,
# and the example Python controller, give the built-in's records (CLI runs, a few seconds).
crawlbench_test(plugin_example_test SOURCES plugin_example_test.cpp LABEL integration
  DEPS nlohmann_json::nlohmann_json)
add_dependencies(plugin_example_test crawlbench)
target_compile_definitions(plugin_example_test PRIVATE CRAWLBENCH_BUILD_DIR="${PROJECT_BINARY_DIR}")
crawlbench_test(external_suite_test SOURCES external_suite_test.cpp LABEL integration
  DEPS nlohmann_json::nlohmann_json)
add_dependencies(external_suite_test crawlbench)
# The compute gate on real physics: the example plugin with more work per tick, gated
# against a baseline run; and under a busy neighbour on the same core (taskset). Serial: with
# ctest -j's other tests as neighbours its timings flaked (failed once in many runs).
crawlbench_test(compute_gate_test SOURCES compute_gate_test.cpp LABEL integration SERIAL
  DEPS nlohmann_json::nlohmann_json)
add_dependencies(compute_gate_test crawlbench leveling_plugin_module)
target_compile_definitions(compute_gate_test PRIVATE
  LEVELING_PLUGIN="$<TARGET_FILE:leveling_plugin_module>")
crawlbench_test(api_adapter_test SOURCES api_adapter_test.cpp DEPS crawlbench::hosting)
