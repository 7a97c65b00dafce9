file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
stepaside_library(stepaside_lio
  SOURCES ${sources}
  DEPS stepaside_core fmt::fmt)
