file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/stepaside/*.cpp)
add_executable(stepaside ${sources})
target_link_libraries(stepaside PRIVATE stepaside_eval stepaside_ros2 CLI11::CLI11 spdlog::spdlog stepaside_warnings)
