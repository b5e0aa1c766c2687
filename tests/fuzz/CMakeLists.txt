# Fuzz targets (README: "Fuzzing"). The bodies are ordinary code: the normal build runs them on
# every seed and kept regression input (fuzz_regression_test); with CRAWLBENCH_FUZZ=ON (clang)
# each target also becomes a libFuzzer program, crawlbench_fuzz_<target> (scripts/fuzz.sh).
set(fuzz_targets config robot mesh heightmap results external_reply)

add_library(crawlbench_fuzz_bodies STATIC
  fuzz_targets.cpp config_body.cpp robot_body.cpp mesh_body.cpp heightmap_body.cpp
  results_body.cpp external_reply_body.cpp)
target_include_directories(crawlbench_fuzz_bodies PUBLIC ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(crawlbench_fuzz_bodies PUBLIC
  CRAWLBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(crawlbench_fuzz_bodies
  PUBLIC crawlbench::core crawlbench::terrain crawlbench::robot crawlbench::sim
         crawlbench::sensors crawlbench::control crawlbench::hosting
         crawlbench::batch crawlbench::analysis crawlbench::study
         nlohmann_json::nlohmann_json
  PRIVATE crawlbench_options)

crawlbench_test(fuzz_regression_test SOURCES fuzz_regression_test.cpp
                DEPS crawlbench_fuzz_bodies crawlbench::app_commands)

if(CRAWLBENCH_FUZZ)
  add_executable(crawlbench_fuzz_seeds seed_corpus_main.cpp)
  target_link_libraries(crawlbench_fuzz_seeds PRIVATE crawlbench_fuzz_bodies crawlbench_options)
  foreach(target IN LISTS fuzz_targets)
    add_executable(crawlbench_fuzz_${target} libfuzzer_entry.cpp)
    target_compile_definitions(crawlbench_fuzz_${target} PRIVATE
      CRAWLBENCH_FUZZ_TARGET="${target}")
    target_link_libraries(crawlbench_fuzz_${target} PRIVATE crawlbench_fuzz_bodies
                                                            crawlbench_options)
    target_link_options(crawlbench_fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
  add_custom_target(crawlbench_fuzz)
  foreach(target IN LISTS fuzz_targets)
    add_dependencies(crawlbench_fuzz crawlbench_fuzz_${target})
  endforeach()
  add_dependencies(crawlbench_fuzz crawlbench_fuzz_seeds)
endif()
