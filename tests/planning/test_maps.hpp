#pragma once
// Small maps built in code for the planning tests.

#include <Eigen/Core>

#include "core/occupancy_grid.hpp"

namespace stepaside::planning::test {

/// A free map covering [x0, x1] x [y0, y1] at `resolution`.
inline OccupancyGrid open_map(double x0, double y0, double x1, double y1, double resolution = 0.05) {
  return OccupancyGrid(static_cast<int>(std::lround((x1 - x0) / resolution)),
                       static_cast<int>(std::lround((y1 - y0) / resolution)), resolution, {x0, y0});
}

/// Marks every cell whose centre lies in [x0, x1] x [y0, y1] with `value`.
inline void fill(OccupancyGrid& map, double x0, double y0, double x1, double y1,
                 std::int8_t value = OccupancyGrid::kOccupied) {
  for (int r = 0; r < map.height; ++r) {
    for (int c = 0; c < map.width; ++c) {
      const Eigen::Vector2d p = map.center_of(c, r);
      if (p.x() >= x0 && p.x() <= x1 && p.y() >= y0 && p.y() <= y1) map.at(c, r) = value;
    }
  }
}

/// open_map with 0.2 m walls just inside its border.
inline OccupancyGrid walled_room(double x0, double y0, double x1, double y1) {
  OccupancyGrid map = open_map(x0, y0, x1, y1);
  fill(map, x0, y0, x1, y0 + 0.2);
  fill(map, x0, y1 - 0.2, x1, y1);
  fill(map, x0, y0, x0 + 0.2, y1);
  fill(map, x1 - 0.2, y0, x1, y1);
  return map;
}

}  // namespace stepaside::planning::test
