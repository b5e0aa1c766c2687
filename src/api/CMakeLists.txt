# The public controller API (src/api/crawlbench/controller.hpp): header-only, so a plugin needs
# nothing of crawlbench to build. Installed as include/crawlbench/controller.hpp with a CMake
# package config: an out-of-tree project does `find_package(crawlbench)` and links
# `crawlbench::controller_api` (README.md, "Evaluate your own controller").
add_library(crawlbench_controller_api INTERFACE)
add_library(crawlbench::controller_api ALIAS crawlbench_controller_api)
target_include_directories(crawlbench_controller_api INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(crawlbench_controller_api INTERFACE cxx_std_17)
set_target_properties(crawlbench_controller_api PROPERTIES EXPORT_NAME controller_api)

install(FILES crawlbench/controller.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/crawlbench)
install(TARGETS crawlbench_controller_api EXPORT crawlbench-targets)
set(CRAWLBENCH_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/crawlbench)
install(EXPORT crawlbench-targets NAMESPACE crawlbench:: DESTINATION ${CRAWLBENCH_CMAKE_DIR})
include(CMakePackageConfigHelpers)
configure_package_config_file(crawlbench-config.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/crawlbench-config.cmake INSTALL_DESTINATION ${CRAWLBENCH_CMAKE_DIR}
  PATH_VARS CMAKE_INSTALL_BINDIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/crawlbench-config-version.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/crawlbench-config.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/crawlbench-config-version.cmake
        DESTINATION ${CRAWLBENCH_CMAKE_DIR})
