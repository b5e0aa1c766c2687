cmake_minimum_required(VERSION 3.25)
project(crawlbench VERSION 0.1.0 LANGUAGES C CXX)

# ---- options -------------------------------------------------------------------------------
option(CRAWLBENCH_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
set(CRAWLBENCH_SANITIZE "" CACHE STRING "Sanitizer build: '' (none), 'address' (ASan+UBSan) or 'thread' (TSan)")
set_property(CACHE CRAWLBENCH_SANITIZE PROPERTY STRINGS "" address thread)
option(CRAWLBENCH_BUILD_TESTS "Build the unit, integration and slow tests" ON)
# Multiplies every test's TIMEOUT property (scripts/sanitize.sh: TSan runs physics 4-10x slower).
set(CRAWLBENCH_TEST_TIMEOUT_FACTOR 1 CACHE STRING "Factor on every test's timeout (an integer)")
option(CRAWLBENCH_BUILD_BENCHMARKS "Build the Google Benchmark programs under tests/bench" ON)
option(CRAWLBENCH_WITH_MPI "Build the MPI run mode when MPI is found" ON)
# libFuzzer targets under tests/fuzz (scripts/fuzz.sh). Needs clang; implies ASan + UBSan.
option(CRAWLBENCH_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# ---- dependencies (Debian 12 packages; see scripts/install-deps.sh) -------------------------
find_package(PkgConfig REQUIRED)
# One Bullet precision everywhere: double. Mixing the float and double builds links and then
# crashes, so every target that touches Bullet gets it through crawlbench::bullet only.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
add_library(crawlbench_bullet INTERFACE)
target_link_libraries(crawlbench_bullet INTERFACE PkgConfig::BULLET)
target_compile_definitions(crawlbench_bullet INTERFACE BT_USE_DOUBLE_PRECISION)
add_library(crawlbench::bullet ALIAS crawlbench_bullet)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(assimp REQUIRED)
find_package(embree 3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(TBB REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(PNG REQUIRED)
find_package(Threads REQUIRED)
# Boost.Math (header-only) for the statistics' special functions and quantiles.
find_package(Boost 1.74 REQUIRED)
if(CRAWLBENCH_WITH_MPI)
  find_package(MPI COMPONENTS CXX)
endif()

if(CRAWLBENCH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CRAWLBENCH_FUZZ needs clang (libFuzzer); configure with "
                        "-DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14")
  endif()
  if(NOT CRAWLBENCH_SANITIZE STREQUAL "" AND NOT CRAWLBENCH_SANITIZE STREQUAL "address")
    message(FATAL_ERROR "CRAWLBENCH_FUZZ runs under ASan + UBSan; CRAWLBENCH_SANITIZE must be "
                        "'' or 'address'")
  endif()
  set(CRAWLBENCH_SANITIZE address CACHE STRING "" FORCE)
endif()

# ---- warnings and sanitizers on an interface target, never in global flags ------------------
add_library(crawlbench_options INTERFACE)
target_compile_options(crawlbench_options INTERFACE -Wall -Wextra -Wpedantic -Wshadow=local
                                                    -Wno-unused-parameter)
# sqrt() and the like without errno: the same values, but no branch to a libm call on every
# square root (and loops with one can then be vectorised). Nothing here reads errno after math.
target_compile_options(crawlbench_options INTERFACE -fno-math-errno)
if(CRAWLBENCH_WERROR)
  target_compile_options(crawlbench_options INTERFACE -Werror)
endif()
if(CRAWLBENCH_SANITIZE STREQUAL "address")
  target_compile_options(crawlbench_options INTERFACE -fsanitize=address,undefined
                                                      -fno-omit-frame-pointer)
  target_link_options(crawlbench_options INTERFACE -fsanitize=address,undefined)
  if(CRAWLBENCH_FUZZ)
    # Coverage feedback for libFuzzer in every library; a UBSan report stops the input (a
    # finding) instead of printing and going on.
    target_compile_options(crawlbench_options INTERFACE -fsanitize=fuzzer-no-link
                                                        -fno-sanitize-recover=undefined)
    target_link_options(crawlbench_options INTERFACE -fno-sanitize-recover=undefined)
  endif()
elseif(CRAWLBENCH_SANITIZE STREQUAL "thread")
  target_compile_options(crawlbench_options INTERFACE -fsanitize=thread -fno-omit-frame-pointer)
  target_link_options(crawlbench_options INTERFACE -fsanitize=thread)
elseif(NOT CRAWLBENCH_SANITIZE STREQUAL "")
  message(FATAL_ERROR "CRAWLBENCH_SANITIZE must be '', 'address' or 'thread' (got '${CRAWLBENCH_SANITIZE}')")
endif()

# Imported targets put their headers on the system include path, so -Werror never trips on them.
include(cmake/CrawlbenchHelpers.cmake)
# Written by tests/bench at generate time; `crawlbench bench` reads it.
set(CRAWLBENCH_BENCHMARK_MANIFEST ${PROJECT_BINARY_DIR}/tests/bench/benchmarks.txt)

include(GNUInstallDirs)
add_subdirectory(src)

if(CRAWLBENCH_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

# ---- install: binary, assets, terrains, configs ---------------------------------------------
install(TARGETS crawlbench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(data_dir assets terrains configs)
  if(EXISTS ${PROJECT_SOURCE_DIR}/${data_dir})
    install(DIRECTORY ${data_dir}/ DESTINATION ${CMAKE_INSTALL_DATADIR}/crawlbench/${data_dir})
  endif()
endforeach()
# The plotting script of `crawlbench report` (found next to the binary: ../share/crawlbench/).
install(DIRECTORY scripts/plots/ DESTINATION ${CMAKE_INSTALL_DATADIR}/crawlbench/scripts/plots)
