# ROS 2 over Cyclone DDS without ROS. idlc generates C types and topic descriptors from our own
# IDL at build time (final extensibility: XCDR1 as rmw_cyclonedds requires; no type information:
# matching by type name only, as with rmw_cyclonedds; ../shared/reference/ros2-mcap.md 1.6).
idlc_generate(TARGET stepaside_ros2_idl FILES ${CMAKE_CURRENT_SOURCE_DIR}/idl/ros2_types.idl
              DEFAULT_EXTENSIBILITY final NO_TYPE_INFO)
# The generated .c is C (designated initializers), compiled once into its own library.
add_library(stepaside_ros2_types STATIC)
target_link_libraries(stepaside_ros2_types PRIVATE stepaside_ros2_idl PUBLIC CycloneDDS::ddsc)
target_include_directories(stepaside_ros2_types PUBLIC ${CMAKE_CURRENT_BINARY_DIR})

file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
stepaside_library(stepaside_ros2
  SOURCES ${sources}
  DEPS stepaside_pipeline stepaside_sim stepaside_formats stepaside_ros2_types fmt::fmt spdlog::spdlog)
