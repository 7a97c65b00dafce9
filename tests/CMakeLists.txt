include(GoogleTest)

# Tests that read ../shared (real recordings) skip with a message when it is absent.
set(STEPASIDE_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "Reference data (optional)")

# One test executable per layer, from the files in tests/<layer>/.
function(stepaside_test_dir layer)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*_test.cpp)
  if(NOT sources)
    return()
  endif()
  set(target stepaside_${layer}_tests)
  add_executable(${target} ${sources})
  target_link_libraries(${target} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main GTest::gmock stepaside_warnings)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${target} PRIVATE
    STEPASIDE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    STEPASIDE_SHARED_DIR="${STEPASIDE_SHARED_DIR}")
  gtest_discover_tests(${target} PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
endfunction()

stepaside_test_dir(core stepaside_core)
stepaside_test_dir(formats stepaside_formats)
stepaside_test_dir(sim stepaside_sim)
stepaside_test_dir(lio stepaside_lio stepaside_sim)
stepaside_test_dir(perception stepaside_perception stepaside_sim)
stepaside_test_dir(prediction stepaside_prediction stepaside_formats)
stepaside_test_dir(planning stepaside_planning stepaside_sim)
stepaside_test_dir(behavior stepaside_behavior)
stepaside_test_dir(pipeline stepaside_pipeline stepaside_sim)
stepaside_test_dir(eval stepaside_eval)
stepaside_test_dir(ros2 stepaside_ros2)

# End-to-end: the CLI runs a scenario and headless Chromium opens its report.
add_test(NAME report_opens_in_chromium
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/e2e/report_in_chromium.sh $<TARGET_FILE:stepaside>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/e2e)
set_tests_properties(report_opens_in_chromium PROPERTIES LABELS integration TIMEOUT 300)

# The MCAP log checked by the reference implementations (@mcap/core, @foxglove/rosmsg2-serialization,
# @foxglove/schemas with ajv; tests/node, installed by scripts/setup --tests).
add_test(NAME run_mcap_validates_with_npm
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/node/check_run_mcap.sh $<TARGET_FILE:stepaside>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/node)
set_tests_properties(run_mcap_validates_with_npm PROPERTIES LABELS integration TIMEOUT 300 SKIP_RETURN_CODE 77)

# Two processes over DDS on loopback (tests/ros2): `stepaside sim --dds` and `stepaside node`
# close the loop on a corridor; the robot must reach its goal without collision.
add_test(NAME dds_closed_loop
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ros2/dds_closed_loop.sh $<TARGET_FILE:stepaside>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/ros2)
set_tests_properties(dds_closed_loop PROPERTIES LABELS integration TIMEOUT 120)

# A ROS 2 bag written by the npm libraries (tests/node/write_bag.mjs) from a full-perception
# corridor run replays through `stepaside replay` to the same tracks as the in-process run.
add_test(NAME bag_replay_matches_in_process_run
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/node/check_bag_replay.sh $<TARGET_FILE:stepaside>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/bag_replay)
set_tests_properties(bag_replay_matches_in_process_run PROPERTIES LABELS integration TIMEOUT 180 SKIP_RETURN_CODE 77)

# The same over DDS with the person of corridor_single and the node on LiDAR + IMU only
# (perception: full, Livox CustomMsg): it must yield, reach its goal and not collide.
add_test(NAME dds_closed_loop_full_perception
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ros2/dds_closed_loop_full.sh $<TARGET_FILE:stepaside>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/ros2_full)
set_tests_properties(dds_closed_loop_full_perception PROPERTIES LABELS integration TIMEOUT 240)
