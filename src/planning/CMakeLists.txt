file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
stepaside_library(stepaside_planning
  SOURCES ${sources}
  DEPS stepaside_prediction Ceres::ceres)
