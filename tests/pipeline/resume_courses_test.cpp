#include "pipeline/resume_courses.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace stepaside::pipeline {
namespace {

// A free 25 x 16 m map at 0.1 m, x from -5 to 20 and y from -8 to 8.
OccupancyGrid free_map() {
  OccupancyGrid grid;
  grid.resolution = 0.1;
  grid.origin = Eigen::Vector2d(-5.0, -8.0);
  grid.width = 250;
  grid.height = 160;
  grid.cells.assign(static_cast<std::size_t>(grid.width * grid.height), 0);
  return grid;
}

// Free but for a wall along y = 1.35 (x from 0 to 20).
DistanceField wall_at_y_1_35() {
  OccupancyGrid grid = free_map();
  for (int col = 50; col < 250; ++col) grid.cells[static_cast<std::size_t>(93 * grid.width + col)] = 100;
  return DistanceField(grid);
}

TEST(ResumeCourses, DetoursStepAsideAheadOfTheRobotInTheConfiguredOrder) {
  const ResumeCourseConfig config;
  const std::vector<Detour> all = detours({0.0, 0.0}, {1.0, 0.0}, {10.0, 0.0}, nullptr, config);
  ASSERT_EQ(all.size(), config.detour_offsets.size());
  for (std::size_t i = 0; i < all.size(); ++i) {
    EXPECT_DOUBLE_EQ(all[i].offset, config.detour_offsets[i]);
    EXPECT_NEAR(all[i].via.x(), config.detour_ahead, 1e-12);
    EXPECT_NEAR(all[i].via.y(), config.detour_offsets[i], 1e-12);  // + is left of +x
    EXPECT_NEAR(all[i].forward.x(), 1.0, 1e-12);
  }
  // The course's direction, not the robot's heading, sets ahead and left.
  const std::vector<Detour> north = detours({0.0, 0.0}, {0.0, 3.0}, {0.0, 10.0}, nullptr, config);
  ASSERT_FALSE(north.empty());
  EXPECT_NEAR(north[0].via.x(), -config.detour_offsets[0], 1e-12);
  EXPECT_NEAR(north[0].via.y(), config.detour_ahead, 1e-12);
  // Nowhere to head for: no detour.
  EXPECT_TRUE(detours({1.0, 1.0}, {1.0, 1.0}, {10.0, 0.0}, nullptr, config).empty());
}

TEST(ResumeCourses, DetoursThatPassTooCloseToAStaticObstacleAreLeftOut) {
  const DistanceField field = wall_at_y_1_35();
  const ResumeCourseConfig config;
  // Lanes at y = +1.5 and +3 cross the wall; those at -1.5 and -3 keep clear of it.
  std::vector<double> kept;
  for (const Detour& d : detours({0.0, 0.0}, {1.0, 0.0}, {10.0, 0.0}, &field, config)) kept.push_back(d.offset);
  EXPECT_EQ(kept, (std::vector<double>{-1.5, -3.0}));
  // The test covers the route's first detour_check_length only: a short check ends before the wall.
  ResumeCourseConfig short_check = config;
  short_check.detour_offsets = {1.0};
  short_check.detour_check_length = 0.5;
  EXPECT_EQ(detours({0.0, 0.0}, {1.0, 0.0}, {10.0, 0.0}, &field, short_check).size(), 1u);
}

// A lamp post 0.3 m beside the -3 m lane, 7.6 m along its route (3.6 m to the via point, 4 m
// on): the side step is clear, the lane is not. Checked over only its first 4 m, the lane was
// taken and the robot, threading between the posts and the lane, touched one (crowd_replay,
// full perception, bench seed 23 with risk.clear_margin 0.15).
TEST(ResumeCourses, ALaneThatRunsIntoAPostFurtherOnIsLeftOut) {
  OccupancyGrid grid = free_map();
  grid.cells[static_cast<std::size_t>(47 * grid.width + 110)] = 100;  // the cell at (6.05, -3.25)
  const DistanceField field(grid);
  ResumeCourseConfig config;
  config.detour_offsets = {-3.0};
  const Eigen::Vector2d goal(16.0, 0.0);
  EXPECT_TRUE(detours({0.0, 0.0}, {1.0, 0.0}, goal, &field, config).empty());
  ResumeCourseConfig side_step_only = config;
  side_step_only.detour_check_length = 4.0;
  EXPECT_EQ(detours({0.0, 0.0}, {1.0, 0.0}, goal, &field, side_step_only).size(), 1u);
}

TEST(ResumeCourses, ALaneRunsBesideTheCourseAndTapersBackToTheGoal) {
  const ResumeCourseConfig config;  // detour_ahead 2 m, merge_taper 2
  ResumeCourseConfig one = config;
  one.detour_offsets = {1.0};
  const std::vector<Detour> lanes = detours({0.0, 0.0}, {1.0, 0.0}, {10.0, 0.0}, nullptr, one);
  ASSERT_EQ(lanes.size(), 1u);
  const Detour& d = lanes[0];
  EXPECT_NEAR((d.lane_end - Eigen::Vector2d(8.0, 1.0)).norm(), 0.0, 1e-12);  // 1 m beside, 2 m before
  using Route = std::vector<Eigen::Vector2d>;
  const Eigen::Vector2d goal(10.0, 0.0);
  EXPECT_EQ(d.route({0.0, 0.0}, goal, config), (Route{{0.0, 0.0}, {2.0, 1.0}, {8.0, 1.0}, {10.0, 0.0}}));
  // Within via_passed_distance of the via point along the course (here having cut the corner):
  // on the lane, heading detour_ahead along it; near its end, for the end.
  EXPECT_EQ(d.route({1.6, 0.2}, goal, config), (Route{{1.6, 0.2}, {3.6, 1.0}, {8.0, 1.0}, {10.0, 0.0}}));
  EXPECT_EQ(d.route({6.5, 1.0}, goal, config), (Route{{6.5, 1.0}, {8.0, 1.0}, {10.0, 0.0}}));
  EXPECT_EQ(d.route({7.6, 1.0}, goal, config), (Route{{7.6, 1.0}, {10.0, 0.0}}));  // never back to the lane's end
  // 3 m beside a goal 6 m ahead there is no room for a lane (it would end before its via point).
  ResumeCourseConfig wide = config;
  wide.detour_offsets = {3.0};
  EXPECT_TRUE(detours({0.0, 0.0}, {1.0, 0.0}, {6.0, 0.0}, nullptr, wide).empty());
}

TEST(ResumeCourses, LaysARouteOutAtConstantSpeedAndHoldsItsEnd) {
  const std::vector<Eigen::Vector2d> route = {{0.0, 0.0}, {1.0, 0.0}, {1.0, 1.0}};
  const std::vector<StampedPose> future = lay_along(route, 5.0, 0.3, 1.0, 0.5, 3.0);
  // 0 to 2 m of walking in 0.5 s steps reach the end at 2 s; the samples stop there.
  ASSERT_EQ(future.size(), 5u);
  EXPECT_DOUBLE_EQ(future.front().t, 5.0);
  EXPECT_NEAR(future[2].pose.t.x(), 1.0, 1e-12);  // the corner, at 1 s
  EXPECT_NEAR(future[3].pose.t.y(), 0.5, 1e-12);
  EXPECT_NEAR(future.back().t, 7.0, 1e-9);
  EXPECT_NEAR(future.back().pose.t.y(), 1.0, 1e-12);
  // A route of one point is the pose held.
  const std::vector<Eigen::Vector2d> here = {{2.0, 3.0}};
  EXPECT_EQ(lay_along(here, 0.0, 0.0, 1.0, 0.1, 3.0).size(), 1u);
  EXPECT_NEAR(point_along(route, 1.5).y(), 0.5, 1e-12);
  EXPECT_NEAR(point_along(route, 9.0).y(), 1.0, 1e-12);
}

TEST(ResumeCourses, RejectsAConfigThatCannotWork) {
  const auto rejects = [](auto change) {
    ResumeCourseConfig c;
    change(c);
    EXPECT_THROW(validate(c), std::invalid_argument);
  };
  rejects([](ResumeCourseConfig& c) { c.detour_offsets = {1.0, 0.0}; });
  rejects([](ResumeCourseConfig& c) { c.detour_offsets = {std::nan("")}; });
  rejects([](ResumeCourseConfig& c) { c.detour_ahead = 0.0; });
  rejects([](ResumeCourseConfig& c) { c.static_clearance = -0.1; });
  rejects([](ResumeCourseConfig& c) { c.merge_taper = -1.0; });
  rejects([](ResumeCourseConfig& c) { c.detour_check_length = std::numeric_limits<double>::infinity(); });
  EXPECT_NO_THROW(validate(ResumeCourseConfig{}));
}

}  // namespace
}  // namespace stepaside::pipeline
