#include "planning/inflated_costmap.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "test_maps.hpp"

namespace stepaside::planning {
namespace {

using Eigen::Vector2d;

TEST(InflatedCostmap, CellsInsideTheRobotRadiusAreBlocked) {
  OccupancyGrid map = test::open_map(0, 0, 4, 4);
  map.at(40, 40) = OccupancyGrid::kOccupied;  // centre (2.025, 2.025)
  const InflatedCostmap costmap(map, InflationConfig{});
  EXPECT_FALSE(costmap.traversable(40 + 7, 40));  // 0.35 m
  EXPECT_TRUE(costmap.traversable(40 + 8, 40));   // 0.40 m
  EXPECT_FALSE(costmap.traversable(-1, 0));
  const InflationConfig& c = costmap.config();
  EXPECT_NEAR(costmap.multiplier(costmap.index(48, 40)),
              1.0 + c.clearance_weight * std::exp(-c.cost_scaling_factor * (0.40 - c.robot_radius)), 1e-6);
  EXPECT_EQ(costmap.multiplier(costmap.index(40 + 20, 40)), 1.0f);  // beyond the inflation radius
}

TEST(InflatedCostmap, SegmentClearanceIsCheckedBetweenCells) {
  OccupancyGrid map = test::open_map(0, 0, 4, 4);
  map.at(40, 40) = OccupancyGrid::kOccupied;
  const InflatedCostmap costmap(map, InflationConfig{});
  // Both ends are far from the obstacle; only the middle of the segment passes close to it.
  const Vector2d obstacle = map.center_of(40, 40);
  EXPECT_TRUE(costmap.segment_cost(obstacle + Vector2d(-1.5, 0.45), obstacle + Vector2d(1.5, 0.45)));
  EXPECT_FALSE(costmap.segment_cost(obstacle + Vector2d(-1.5, 0.30), obstacle + Vector2d(1.5, 0.30)));
  EXPECT_FALSE(costmap.segment_cost(obstacle + Vector2d(-1.2, -1.0), obstacle + Vector2d(1.0, 1.3)));
  // Far from everything the cost is the length.
  const auto far = costmap.segment_cost({0.2, 3.5}, {3.7, 3.6});
  ASSERT_TRUE(far);
  EXPECT_NEAR(*far, std::hypot(3.5, 0.1), 1e-9);
  // Leaving the map is never clear.
  EXPECT_FALSE(costmap.segment_cost({0.2, 3.5}, {4.5, 3.5}));
}

TEST(InflatedCostmap, UnknownCellsFollowTheConfig) {
  OccupancyGrid map = test::open_map(0, 0, 4, 4);
  test::fill(map, 1.9, 0, 2.1, 4, OccupancyGrid::kUnknown);
  InflationConfig config;
  EXPECT_FALSE(InflatedCostmap(map, config).segment_cost({1, 2}, {3, 2}));
  config.unknown_is_free = true;
  EXPECT_TRUE(InflatedCostmap(map, config).segment_cost({1, 2}, {3, 2}));
}

}  // namespace
}  // namespace stepaside::planning
