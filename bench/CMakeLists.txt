# One Google Benchmark executable per file: bench/<name>.cpp -> bin/bench_<name>.
# Benchmarks on recorded data (../shared) skip with a message when it is absent.
set(STEPASIDE_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "Reference data (optional)")
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(source ${sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(bench_${name} ${source})
  target_link_libraries(bench_${name} PRIVATE stepaside_eval benchmark::benchmark benchmark::benchmark_main stepaside_warnings)
  target_compile_definitions(bench_${name} PRIVATE STEPASIDE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             STEPASIDE_SHARED_DIR="${STEPASIDE_SHARED_DIR}")
  if(name MATCHES "^node")  # the ROS 2 node's benchmarks (src/ros2 sits beside eval, not below it)
    target_link_libraries(bench_${name} PRIVATE stepaside_ros2)
  endif()
endforeach()
