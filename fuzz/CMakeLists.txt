# libFuzzer targets for every parser that reads user files (clang only: the `fuzz` preset).
# Run one: build/fuzz/bin/fuzz_pgm fuzz/corpus/pgm -max_total_time=60
foreach(name pgm scenario lidar_log pedestrians pcd mcap cdr)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE stepaside_sim stepaside_warnings)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
