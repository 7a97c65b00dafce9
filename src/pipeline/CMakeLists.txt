file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
stepaside_library(stepaside_pipeline
  SOURCES ${sources}
  DEPS stepaside_behavior stepaside_planning stepaside_prediction stepaside_perception stepaside_lio stepaside_formats fmt::fmt)
