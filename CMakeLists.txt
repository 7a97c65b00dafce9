cmake_minimum_required(VERSION 3.25)
project(stepaside VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

option(STEPASIDE_BUILD_TESTS "Build the unit and integration tests" ON)
option(STEPASIDE_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
option(STEPASIDE_BUILD_FUZZERS "Build the libFuzzer targets (needs clang)" OFF)
option(STEPASIDE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

# A second checkout of the same code (CI's fresh clone, another worktree) reuses what the first
# compiled when ccache is installed (scripts/setup installs it). CCACHE_BASEDIR makes the cache
# key independent of where the checkout lives.
option(STEPASIDE_CCACHE "Compile through ccache when it is installed" ON)
find_program(STEPASIDE_CCACHE_PROGRAM ccache)
if(STEPASIDE_CCACHE AND STEPASIDE_CCACHE_PROGRAM)
  set(stepaside_ccache_launcher ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${PROJECT_SOURCE_DIR} ${STEPASIDE_CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${stepaside_ccache_launcher})
  set(CMAKE_C_COMPILER_LAUNCHER ${stepaside_ccache_launcher})
  # Debug information (debug, asan) then names files relative to the checkout: ccache hashes the
  # remapped build directory instead of the real one, and shares those objects too.
  add_compile_options(-fdebug-prefix-map=${PROJECT_SOURCE_DIR}=.)
endif()

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

# Binaries land in build/<preset>/bin so the README can name one place.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Ceres REQUIRED)
# ROS 2 over DDS (src/ros2): Cyclone's C API; idlc's generated types are C, so C is enabled too.
find_package(CycloneDDS REQUIRED)
enable_language(C)

# Warnings apply to our targets only (not to third-party headers, which come in as SYSTEM).
add_library(stepaside_warnings INTERFACE)
target_compile_options(stepaside_warnings INTERFACE -Wall -Wextra -Wpedantic)

if(STEPASIDE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(src)
add_subdirectory(apps)

if(STEPASIDE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(STEPASIDE_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

if(STEPASIDE_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
