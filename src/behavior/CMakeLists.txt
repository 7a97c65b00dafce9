file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
stepaside_library(stepaside_behavior
  SOURCES ${sources}
  DEPS stepaside_planning fmt::fmt)
