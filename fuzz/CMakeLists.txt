# libFuzzer targets for every parser that reads user files (clang only: the `fuzz` preset).
# Run one: build/fuzz/bin/fuzz_pgm fuzz/corpus/pgm -max_total_time=60
foreach(name pgm scenario lidar_log pedestrians pcd mcap cdr)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE stepaside_sim stepaside_warnings)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
# The Livox CustomMsg decoder lives in src/ros2, whose library needs Cyclone DDS and the whole
# Pipeline; the decoder itself needs only formats, so its one source is compiled in here.
add_executable(fuzz_livox_cdr fuzz_livox_cdr.cpp ${PROJECT_SOURCE_DIR}/src/ros2/livox_cdr.cpp)
target_link_libraries(fuzz_livox_cdr PRIVATE stepaside_formats stepaside_warnings)
target_compile_options(fuzz_livox_cdr PRIVATE -fsanitize=fuzzer)
target_link_options(fuzz_livox_cdr PRIVATE -fsanitize=fuzzer)
