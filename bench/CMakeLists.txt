# One Google Benchmark executable per file: bench/<name>.cpp -> bin/bench_<name>.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(source ${sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(bench_${name} ${source})
  target_link_libraries(bench_${name} PRIVATE stepaside_eval benchmark::benchmark benchmark::benchmark_main stepaside_warnings)
  target_compile_definitions(bench_${name} PRIVATE STEPASIDE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
