set(build_info_cpp ${CMAKE_CURRENT_BINARY_DIR}/build_info.cpp)
add_custom_target(crawlbench_build_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${build_info_cpp}
          -DVERSION=${PROJECT_VERSION} -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
          "-DCOMPILER=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
          -P ${PROJECT_SOURCE_DIR}/cmake/WriteBuildInfo.cmake
  BYPRODUCTS ${build_info_cpp}
  COMMENT "Stamping the build with its git revision")

crawlbench_library(core
  SOURCES config_document.cpp config_reader.cpp files.cpp mesh_import.cpp rng.cpp statistics.cpp text.cpp ${build_info_cpp}
  DEPS Eigen3::Eigen yaml-cpp assimp::assimp Boost::headers)
add_dependencies(crawlbench_core crawlbench_build_info)
# Where `cmake --install` puts assets, terrains and configs: the last place
# core::resolve_data_path looks.
target_compile_definitions(crawlbench_core PRIVATE
  CRAWLBENCH_INSTALL_DATADIR="${CMAKE_INSTALL_FULL_DATADIR}/crawlbench")
