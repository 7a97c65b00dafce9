#include "core/occupancy_grid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/random.hpp"

namespace stepaside {
namespace {

TEST(DistanceField, MatchesBruteForceOnRandomGrid) {
  OccupancyGrid grid(37, 23, 0.1, {-1.0, 2.0});
  Rng rng(7);
  for (auto& c : grid.cells) c = rng.uniform() < 0.05 ? OccupancyGrid::kOccupied : OccupancyGrid::kFree;
  const DistanceField field(grid);
  for (int r = 0; r < grid.height; ++r) {
    for (int c = 0; c < grid.width; ++c) {
      double best = std::numeric_limits<double>::infinity();
      for (int rr = 0; rr < grid.height; ++rr)
        for (int cc = 0; cc < grid.width; ++cc)
          if (grid.occupied(cc, rr)) best = std::min(best, std::hypot(cc - c, rr - r) * 0.1);
      ASSERT_NEAR(field.at(c, r), best, 1e-5) << c << "," << r;
    }
  }
}

TEST(DistanceField, QueryBetweenCellsAndOutside) {
  OccupancyGrid grid(20, 20, 0.5, {0.0, 0.0});
  grid.at(10, 10) = OccupancyGrid::kOccupied;
  const DistanceField field(grid);
  EXPECT_NEAR(field.distance(grid.center_of(10, 10)), 0.0, 1e-9);
  EXPECT_NEAR(field.distance(grid.center_of(14, 10)), 2.0, 1e-6);
  // Gradient points away from the obstacle.
  const Eigen::Vector2d g = field.gradient(grid.center_of(14, 10));
  EXPECT_GT(g.x(), 0.9);
  EXPECT_NEAR(g.y(), 0.0, 0.1);
  // Outside the grid the distance keeps growing.
  EXPECT_GT(field.distance({-3.0, 5.25}), field.distance({0.25, 5.25}));
}

TEST(DistanceField, EmptyGridIsInfinitelyFar) {
  const OccupancyGrid grid(5, 5, 0.1, {0.0, 0.0});
  const DistanceField field(grid);
  EXPECT_TRUE(std::isinf(field.distance({0.2, 0.2})));
}

}  // namespace
}  // namespace stepaside
