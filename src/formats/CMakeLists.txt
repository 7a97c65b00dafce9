find_package(zstd REQUIRED)  # MCAP chunk compression (Debian libzstd-dev)
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
stepaside_library(stepaside_formats
  SOURCES ${sources}
  DEPS stepaside_core yaml-cpp nlohmann_json::nlohmann_json fmt::fmt zstd::libzstd_shared)
