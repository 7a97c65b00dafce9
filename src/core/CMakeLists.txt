stepaside_library(stepaside_core
  SOURCES occupancy_grid.cpp
  DEPS Eigen3::Eigen)
