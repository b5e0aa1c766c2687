# An example controller plugin, built as its own project against an installed crawlbench:
#   cmake -S tests/examples/plugin -B build-plugin -DCMAKE_PREFIX_PATH=/where/crawlbench/is
#   cmake --build build-plugin      -> build-plugin/libleveling_plugin.so
# and in a suite:  controller: {plugin: build-plugin/libleveling_plugin.so, params: {...}}
cmake_minimum_required(VERSION 3.16)
project(leveling_plugin LANGUAGES CXX)

find_package(crawlbench 0.1 REQUIRED)

# MODULE: a library for dlopen, never linked against.
add_library(leveling_plugin MODULE leveling_plugin.cpp)
target_link_libraries(leveling_plugin PRIVATE crawlbench::controller_api)
set_target_properties(leveling_plugin PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON
                      CXX_EXTENSIONS OFF PREFIX "lib" CXX_VISIBILITY_PRESET hidden)
target_compile_options(leveling_plugin PRIVATE -Wall -Wextra)
