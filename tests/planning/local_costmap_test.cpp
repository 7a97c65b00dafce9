#include "planning/local_costmap.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "planning/test_maps.hpp"

namespace stepaside::planning {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
using prediction::PredictedPerson;

bool occupied_at(const LocalCostmap& map, const Eigen::Vector2d& p) {
  const auto cell = map.grid().cell_of(p);
  return cell && map.grid().at(cell->x(), cell->y()) == OccupancyGrid::kOccupied;
}

TEST(LocalCostmap, IsARobotCentredGridSnappedToTheResolution) {
  LocalCostmap map;
  const Eigen::Vector2d robot(3.012, -1.987);
  ASSERT_TRUE(map.update(robot, nullptr, {}, {}).accepted);
  const OccupancyGrid& g = map.grid();
  EXPECT_EQ(g.width, 200);
  EXPECT_EQ(g.height, 200);
  EXPECT_DOUBLE_EQ(g.resolution, 0.05);
  EXPECT_NEAR(std::remainder(g.origin.x(), 0.05), 0.0, 1e-9);
  EXPECT_NEAR(std::remainder(g.origin.y(), 0.05), 0.0, 1e-9);
  const Eigen::Vector2d centre = 0.5 * (g.origin + g.extent_max());
  EXPECT_LE((centre - robot).cwiseAbs().maxCoeff(), 0.05);
  EXPECT_TRUE(std::isinf(map.distance(robot))) << "nothing to be near";
}

TEST(LocalCostmap, FusesTheKnownMapAndStaticPointsInTheHeightBand) {
  // A known map with a wall at x in [2, 2.2] and an unknown patch at y in [3, 4].
  OccupancyGrid known = test::open_map(-10.0, -10.0, 10.0, 10.0);
  test::fill(known, 2.0, -10.0, 2.2, 10.0);
  test::fill(known, -5.0, 3.0, -4.0, 4.0, OccupancyGrid::kUnknown);
  const std::vector<Eigen::Vector3d> points = {
      {-2.0, 0.0, 0.3},    // in the band: an obstacle
      {-2.0, 1.0, 1.5},    // a table top above the robot
      {-2.0, -1.0, 0.02},  // a ground return
      {40.0, 0.0, 0.3},    // beyond the grid
      {kNaN, 0.0, 0.3},
  };
  LocalCostmap map;
  const CostmapFusion fusion = map.update({0.0, 0.0}, &known, points, {});
  EXPECT_EQ(fusion.static_points_used, 1);
  EXPECT_EQ(fusion.static_points_out_of_band, 2);
  EXPECT_EQ(fusion.static_points_outside, 1);
  EXPECT_EQ(fusion.static_points_not_finite, 1);
  EXPECT_TRUE(occupied_at(map, {2.1, 0.0}));
  EXPECT_TRUE(occupied_at(map, {-2.0, 0.0}));
  EXPECT_FALSE(occupied_at(map, {-2.0, 1.0}));
  EXPECT_FALSE(occupied_at(map, {-2.0, -1.0}));
  EXPECT_TRUE(occupied_at(map, {-4.5, 3.5})) << "unknown counts as an obstacle by default";
  // d(x) is exact: the robot is 2 m from both the wall's face and the point.
  EXPECT_NEAR(map.distance({0.0, 0.0}), 2.0, 0.05);
  EXPECT_NEAR(map.distance({1.0, 0.0}), 1.0, 0.05);

  LocalCostmapConfig config;
  config.unknown_is_obstacle = false;
  LocalCostmap lenient(config);
  lenient.update({0.0, 0.0}, &known, {}, {});
  EXPECT_FALSE(occupied_at(lenient, {-4.5, 3.5}));
}

TEST(LocalCostmap, AStaticPointNextToAKnownWallIsThatWallAndMarksNothing) {
  // The wall's face at x = 2; the LiDAR's range noise puts some of its returns in front of it.
  OccupancyGrid known = test::open_map(-10.0, -10.0, 10.0, 10.0);
  test::fill(known, 2.0, -10.0, 2.2, 10.0);
  const std::vector<Eigen::Vector3d> points = {
      {1.99, 0.0, 0.3},   // a centimetre short: the face itself
      {1.91, 0.5, 0.3},   // 9 cm short: within the 0.1 m tolerance
      {1.87, -0.5, 0.3},  // 13 cm short: something in front of the wall
      {-2.0, 0.0, 0.3},   // far from anything known: an obstacle the map does not have
  };
  LocalCostmap map;
  const CostmapFusion fusion = map.update({0.0, 0.0}, &known, points, {});
  EXPECT_EQ(fusion.static_points_on_known, 2);
  EXPECT_EQ(fusion.static_points_used, 2);
  EXPECT_FALSE(occupied_at(map, {1.97, 0.0}));
  EXPECT_FALSE(occupied_at(map, {1.91, 0.5}));
  EXPECT_TRUE(occupied_at(map, {1.87, -0.5}));
  EXPECT_TRUE(occupied_at(map, {-2.0, 0.0}));
  // The wall stays where the map has it, 2 m away, not where the short returns are.
  EXPECT_NEAR(map.distance({0.0, 0.5}), 2.0, 0.05);

  LocalCostmapConfig config;
  config.known_obstacle_tolerance = 0.0;
  LocalCostmap every_point(config);
  EXPECT_EQ(every_point.update({0.0, 0.0}, &known, points, {}).static_points_used, 4);
  EXPECT_LT(every_point.distance({0.0, 0.5}), 1.95) << "the 9 cm short return is a wall in front of the wall";
}

TEST(LocalCostmap, SweepsEachPersonAlongThePredictedMotionLongerWhenFaster) {
  const std::vector<PredictedPerson> people = {
      {1, {0.0, 2.0}, {0.0, 0.0}},   // standing: its own footprint only
      {2, {-3.0, 0.0}, {0.6, 0.0}},  // slow walker along +x: 1.5 m ahead
      {3, {-3.0, -3.0}, {1.4, 0.0}}, // fast walker along +x: 3.5 m ahead
  };
  LocalCostmapConfig config;
  config.sweep_time = 2.5;  // the lengths above
  LocalCostmap map(config);
  const CostmapFusion fusion = map.update({0.0, 0.0}, nullptr, {}, people);
  EXPECT_EQ(fusion.people_swept, 3);
  EXPECT_TRUE(occupied_at(map, {0.0, 2.0}));
  EXPECT_TRUE(occupied_at(map, {0.25, 2.0}));
  EXPECT_FALSE(occupied_at(map, {0.4, 2.0}));
  EXPECT_TRUE(occupied_at(map, {-3.0 + 1.4, 0.0}));
  EXPECT_FALSE(occupied_at(map, {-3.0 + 2.0, 0.0}));
  EXPECT_FALSE(occupied_at(map, {-3.5, 0.0})) << "not swept backwards";
  EXPECT_TRUE(occupied_at(map, {-3.0 + 3.4, -3.0}));
  EXPECT_TRUE(occupied_at(map, {-3.0 + 1.7, -3.0 + 0.25}));
  EXPECT_FALSE(occupied_at(map, {-3.0 + 1.7, -3.0 + 0.4}));
  // The distance field sees the swept region: 0.7 m above the fast walker's capsule edge is 1 m
  // from its centre line.
  EXPECT_NEAR(map.distance({-1.0, -2.0}), 0.7, 0.05);
}

TEST(LocalCostmap, SkipsBadPeopleAndKeepsTheMapForABadRobotPosition) {
  const std::vector<PredictedPerson> people = {
      {1, {1.0, 0.0}, {0.0, 0.0}},
      {2, {kNaN, 0.0}, {0.0, 0.0}},
      {3, {2.0, 0.0}, {1e300, 0.0}},  // finite but absurd: clipped, no crash
  };
  LocalCostmap map;
  const CostmapFusion fusion = map.update({0.0, 0.0}, nullptr, {}, people);
  EXPECT_EQ(fusion.people_swept, 2);
  EXPECT_EQ(fusion.people_not_finite, 1);
  ASSERT_TRUE(occupied_at(map, {1.0, 0.0}));
  const CostmapFusion bad = map.update({kNaN, 0.0}, nullptr, {}, {});
  EXPECT_FALSE(bad.accepted);
  EXPECT_FALSE(map.update({1e12, 0.0}, nullptr, {}, {}).accepted);
  EXPECT_TRUE(occupied_at(map, {1.0, 0.0})) << "a rejected update leaves the map";
  EXPECT_EQ(map.robot_position(), Eigen::Vector2d(0.0, 0.0));
}

TEST(LocalCostmap, RejectsAConfigThatCannotWork) {
  LocalCostmapConfig config;
  config.resolution = 0.0;
  EXPECT_THROW(LocalCostmap{config}, std::invalid_argument);
  config = {};
  config.size = 1000.0;
  EXPECT_THROW(LocalCostmap{config}, std::invalid_argument);
  config = {};
  config.min_obstacle_height = 1.0;
  EXPECT_THROW(LocalCostmap{config}, std::invalid_argument);
  config = {};
  config.sweep_time = -1.0;
  EXPECT_THROW(LocalCostmap{config}, std::invalid_argument);
  config = {};
  config.known_obstacle_tolerance = -0.1;
  EXPECT_THROW(LocalCostmap{config}, std::invalid_argument);
}

}  // namespace
}  // namespace stepaside::planning
