file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
stepaside_library(stepaside_eval
  SOURCES ${sources}
  DEPS stepaside_sim stepaside_formats spdlog::spdlog)
