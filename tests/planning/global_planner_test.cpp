#include "planning/global_planner.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/random.hpp"
#include "formats/map_server.hpp"
#include "test_maps.hpp"

namespace stepaside::planning {
namespace {

using Eigen::Vector2d;
using test::fill;

// Smallest distance to an obstacle along the path, sampled every 2 mm (independent of the
// planner's own exact check).
double clearance_of(const InflatedCostmap& map, const std::vector<Vector2d>& path) {
  double lowest = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k + 1 < path.size(); ++k) {
    const int samples = static_cast<int>(std::ceil((path[k + 1] - path[k]).norm() / 0.002));
    for (int i = 0; i <= samples; ++i) {
      const Vector2d p = path[k] + (path[k + 1] - path[k]) * (i / double(samples));
      lowest = std::min(lowest, map.distance_field().distance(p));
    }
  }
  return lowest;
}

TEST(GlobalPlanner, OpenMapPathIsNearlyStraight) {
  GlobalPlanner planner(test::open_map(0, 0, 20, 20));
  const Vector2d start(1.3, 2.1), goal(18.7, 15.2);
  const GlobalPlan plan = planner.plan(start, goal);
  ASSERT_TRUE(plan.ok()) << to_string(plan.status);
  EXPECT_EQ(plan.path.front(), start);
  EXPECT_EQ(plan.path.back(), goal);
  const double euclid = (goal - start).norm();
  EXPECT_LT(plan.length, 1.01 * euclid);

  // The grid path alone is octile, several % longer: the shortcutting is what straightens it.
  GlobalPlannerConfig raw;
  raw.shortcut = false;
  GlobalPlanner grid_only(test::open_map(0, 0, 20, 20), raw);
  const GlobalPlan staircase = grid_only.plan(start, goal);
  ASSERT_TRUE(staircase.ok());
  EXPECT_GT(staircase.length, 1.04 * euclid);
}

// Room 10 m x 6 m split at x = 5 by a 0.2 m wall with a door of `door` metres centred on y = 0.
OccupancyGrid room_with_door(double door) {
  OccupancyGrid map = test::walled_room(0, -3, 10, 3);
  fill(map, 4.9, -3, 5.1, -door / 2 - 1e-6);
  fill(map, 4.9, door / 2 + 1e-6, 5.1, 3);
  return map;
}

TEST(GlobalPlanner, PassesAOneMetreDoorwayWithAGo1Footprint) {
  GlobalPlannerConfig config;
  config.inflation.robot_radius = std::hypot(0.65 / 2, 0.30 / 2);  // any heading fits
  GlobalPlanner planner(room_with_door(1.0), config);
  const GlobalPlan plan = planner.plan({2.0, 1.8}, {8.0, -1.8});
  ASSERT_TRUE(plan.ok()) << to_string(plan.status);
  EXPECT_GE(clearance_of(planner.costmap(), plan.path), config.inflation.robot_radius);
  // It crosses the wall's line inside the doorway.
  bool crossed = false;
  for (size_t k = 0; k + 1 < plan.path.size(); ++k) {
    const Vector2d a = plan.path[k], b = plan.path[k + 1];
    if ((a.x() - 5.0) * (b.x() - 5.0) > 0.0) continue;
    const double y = a.y() + (5.0 - a.x()) / (b.x() - a.x()) * (b.y() - a.y());
    EXPECT_LT(std::abs(y), 0.5 - config.inflation.robot_radius + 0.05);
    crossed = true;
  }
  EXPECT_TRUE(crossed);
}

TEST(GlobalPlanner, FallsBackToFullResolutionForADoorTheCoarseSearchMisses) {
  // 0.8 m leaves two cells of traversable width, which no 2 x 2 block fits.
  GlobalPlanner planner(room_with_door(0.8));
  const GlobalPlan plan = planner.plan({2.0, 1.8}, {8.0, -1.8});
  ASSERT_TRUE(plan.ok()) << to_string(plan.status);
  EXPECT_FALSE(plan.coarse);
  EXPECT_GE(clearance_of(planner.costmap(), plan.path), planner.config().inflation.robot_radius);

  GlobalPlanner wide(room_with_door(1.0));
  EXPECT_TRUE(wide.plan({2.0, 1.8}, {8.0, -1.8}).coarse);
}

TEST(GlobalPlanner, NoPathThroughAWallOrADoorTooNarrow) {
  for (const double door : {0.0, 0.6}) {  // 0.6 m < the 0.72 m the robot needs
    GlobalPlanner planner(room_with_door(door));
    const GlobalPlan plan = planner.plan({2.0, 1.8}, {8.0, -1.8});
    EXPECT_EQ(plan.status, GlobalPlan::Status::kNoPath) << "door " << door;
    EXPECT_TRUE(plan.path.empty());
    EXPECT_GT(plan.expanded, 0);
  }
}

TEST(GlobalPlanner, SmoothedPathsKeepTheRobotRadiusInClutter) {
  OccupancyGrid map = test::walled_room(0, 0, 20, 20);
  Rng rng(3);
  for (int i = 0; i < 25; ++i) {
    const double x = rng.uniform(1, 18), y = rng.uniform(1, 18);
    fill(map, x, y, x + rng.uniform(0.4, 1.5), y + rng.uniform(0.4, 1.5));
  }
  int planned = 0;
  // Without the clearance cost the shortest path grazes every obstacle at exactly the robot
  // radius: the hardest case for the line-of-sight check.
  for (const double clearance_weight : {2.0, 0.0}) {
    GlobalPlannerConfig config;
    config.inflation.clearance_weight = clearance_weight;
    GlobalPlanner planner(map, config);
    config.shortcut = false;
    GlobalPlanner grid_only(map, config);
    Rng pairs(4);
    for (int i = 0; i < 12; ++i) {
      const Vector2d start(pairs.uniform(1, 19), pairs.uniform(1, 19));
      const Vector2d goal(pairs.uniform(1, 19), pairs.uniform(1, 19));
      const auto s = map.cell_of(start), g = map.cell_of(goal);
      if (!planner.costmap().traversable(s->x(), s->y()) || !planner.costmap().traversable(g->x(), g->y()))
        continue;
      const GlobalPlan plan = planner.plan(start, goal);
      const GlobalPlan staircase = grid_only.plan(start, goal);
      ASSERT_EQ(plan.status, staircase.status);
      if (!plan.ok()) continue;
      ++planned;
      EXPECT_GE(clearance_of(planner.costmap(), plan.path), config.inflation.robot_radius)
          << "pair " << i << " weight " << clearance_weight;
      EXPECT_LE(plan.length, staircase.length + 1e-9);
      EXPECT_LT(plan.path.size(), staircase.path.size());
      EXPECT_FALSE(planner.first_blocked_segment(plan.path));
    }
  }
  EXPECT_GE(planned, 12);
}

TEST(GlobalPlanner, PrefersClearanceWhenThereIsRoom) {
  // Start and goal 0.575 m from a wall, 10 m apart: hugging the wall costs, so the path moves out.
  const OccupancyGrid map = test::walled_room(0, 0, 12, 6);
  const Vector2d start(1.0, 0.75), goal(11.0, 0.75);
  const auto farthest = [&](const GlobalPlan& plan) {
    double most = 0.0;
    for (const Vector2d& p : plan.path) most = std::max(most, p.y() - 0.175);
    return most;
  };
  GlobalPlanner planner(map);
  const GlobalPlan plan = planner.plan(start, goal);
  ASSERT_TRUE(plan.ok());
  EXPECT_GT(farthest(plan), 0.9);

  GlobalPlannerConfig indifferent;
  indifferent.inflation.clearance_weight = 0.0;
  GlobalPlanner shortest(map, indifferent);
  const GlobalPlan straight = shortest.plan(start, goal);
  ASSERT_TRUE(straight.ok());
  EXPECT_LT(farthest(straight), 0.6);
  EXPECT_LT(straight.length, plan.length);
}

TEST(GlobalPlanner, ReplansAroundANewlyBlockedCorridor) {
  // A 20 m x 8 m hall with a block in the middle: a wide corridor below it, a narrow one above.
  OccupancyGrid map = test::walled_room(0, -4, 20, 4);
  fill(map, 4, -1, 16, 2.5);
  GlobalPlanner planner(map);
  const GlobalPlan before = planner.plan({2.0, 0.0}, {18.0, 0.0});
  ASSERT_TRUE(before.ok());
  double lowest_y = 0.0;
  for (const Vector2d& p : before.path) lowest_y = std::min(lowest_y, p.y());
  EXPECT_LT(lowest_y, -1.0) << "takes the wide corridor";
  EXPECT_FALSE(planner.first_blocked_segment(before.path));

  // Something now blocks the wide corridor; the robot notices from inside it.
  fill(map, 9, -4, 10, -1);
  planner.set_map(map);
  ASSERT_TRUE(planner.first_blocked_segment(before.path));
  const Vector2d here(6.0, -2.4);
  const GlobalPlan after = planner.plan(here, {18.0, 0.0});
  ASSERT_TRUE(after.ok()) << to_string(after.status);
  EXPECT_EQ(after.path.front(), here);
  EXPECT_FALSE(planner.first_blocked_segment(after.path));
  double highest_y = 0.0;
  for (const Vector2d& p : after.path) highest_y = std::max(highest_y, p.y());
  EXPECT_GT(highest_y, 2.5) << "turns back to the narrow corridor";
  EXPECT_GE(clearance_of(planner.costmap(), after.path), planner.config().inflation.robot_radius);
}

TEST(GlobalPlanner, StartOrGoalInCollision) {
  OccupancyGrid map = test::walled_room(0, 0, 10, 6);
  fill(map, 6, 2, 8, 4);
  GlobalPlanner planner(map);

  // Pressed against the west wall (0.275 m from it): snapped out, the path still starts there.
  const Vector2d against_wall(0.45, 3.0);
  const GlobalPlan snapped = planner.plan(against_wall, {4.0, 1.0});
  ASSERT_TRUE(snapped.ok()) << to_string(snapped.status);
  EXPECT_EQ(snapped.path.front(), against_wall);
  EXPECT_EQ(snapped.goal, Vector2d(4.0, 1.0));

  // A goal just inside the inflated band of the block ends on the nearest free cell.
  const GlobalPlan near_block = planner.plan({2.0, 3.0}, {5.8, 3.0});
  ASSERT_TRUE(near_block.ok());
  EXPECT_NEAR(near_block.goal.x(), 6.0 - 0.025 - 0.36, 0.05);
  EXPECT_EQ(near_block.path.back(), near_block.goal);

  EXPECT_EQ(planner.plan({2.0, 3.0}, {7.0, 3.0}).status, GlobalPlan::Status::kGoalBlocked);
  EXPECT_EQ(planner.plan({7.0, 3.0}, {2.0, 3.0}).status, GlobalPlan::Status::kStartBlocked);
  EXPECT_EQ(planner.plan({-1.0, 3.0}, {2.0, 3.0}).status, GlobalPlan::Status::kStartOutsideMap);
  EXPECT_EQ(planner.plan({2.0, 3.0}, {2.0, 30.0}).status, GlobalPlan::Status::kGoalOutsideMap);
}

TEST(GlobalPlanner, UnknownCellsAreObstaclesUnlessConfiguredFree) {
  OccupancyGrid map = test::walled_room(0, 0, 10, 6);
  fill(map, 4.9, 0, 5.1, 6);
  fill(map, 4.0, 2.0, 6.0, 4.0, OccupancyGrid::kUnknown);  // an unmapped gap in the wall
  EXPECT_EQ(GlobalPlanner(map).plan({2, 3}, {8, 3}).status, GlobalPlan::Status::kNoPath);
  GlobalPlannerConfig optimistic;
  optimistic.inflation.unknown_is_free = true;
  EXPECT_TRUE(GlobalPlanner(map, optimistic).plan({2, 3}, {8, 3}).ok());
}

TEST(GlobalPlanner, PlansAcrossTheHallMap) {
  const OccupancyGrid map = formats::load_map(STEPASIDE_SOURCE_DIR "/scenarios/maps/hall.yaml");
  GlobalPlanner planner(map);
  const GlobalPlan plan = planner.plan({-5.5, -4.5}, {5.5, 4.5});
  ASSERT_TRUE(plan.ok()) << to_string(plan.status);
  EXPECT_LT(plan.length, 1.02 * std::hypot(11.0, 9.0));
  EXPECT_GE(clearance_of(planner.costmap(), plan.path), planner.config().inflation.robot_radius);
}

}  // namespace
}  // namespace stepaside::planning
