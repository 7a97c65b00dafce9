#include "planning/avoidance_heading.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "test_maps.hpp"

namespace stepaside::planning {
namespace {

// A 2.2 m corridor along x (walls beyond y = +-1.1) that ends in an open hall at x > 6 m.
DistanceField corridor_into_hall() {
  OccupancyGrid map = test::open_map(-2.0, -4.0, 12.0, 4.0);
  test::fill(map, -2.0, 1.1, 6.0, 4.0);
  test::fill(map, -2.0, -4.0, 6.0, -1.1);
  return DistanceField(map);
}

TEST(AvoidanceHeading, SquaresUpWithTheWallBesideTheAvoidancePointEitherWayRound) {
  const DistanceField walls = corridor_into_hall();
  const AvoidanceHeadingConfig config;
  const Eigen::Vector2d by_the_wall(2.0, -0.84);
  // 0.1 rad askew either way: parallel to the wall, facing the way it faced.
  EXPECT_NEAR(avoidance_heading(by_the_wall, 0.1, walls, config), 0.0, 1e-9);
  EXPECT_NEAR(avoidance_heading(by_the_wall, -0.1, walls, config), 0.0, 1e-9);
  // Facing back down the corridor, parallel is pi (no turn round).
  const double back = avoidance_heading(by_the_wall, M_PI - 0.1, walls, config);
  EXPECT_NEAR(std::cos(back), -1.0, 1e-9);
  EXPECT_NEAR(std::sin(back), 0.0, 1e-9);
  // By the other wall, the same.
  EXPECT_NEAR(avoidance_heading({2.0, 0.84}, -0.12, walls, config), 0.0, 1e-9);
}

TEST(AvoidanceHeading, KeepsTheHeadingAwayFromWallsAtLargeAnglesAndOnBadInput) {
  const DistanceField walls = corridor_into_hall();
  const AvoidanceHeadingConfig config;
  // On the corridor's centre line, 1.1 m from either wall: beyond reach.
  EXPECT_DOUBLE_EQ(avoidance_heading({2.0, 0.0}, 0.1, walls, config), 0.1);
  // Out in the hall.
  EXPECT_DOUBLE_EQ(avoidance_heading({9.0, 0.0}, 0.1, walls, config), 0.1);
  // Just over max_turn from parallel: kept; just under: turned.
  const Eigen::Vector2d by_the_wall(2.0, -0.84);
  EXPECT_DOUBLE_EQ(avoidance_heading(by_the_wall, config.max_turn + 0.01, walls, config), config.max_turn + 0.01);
  EXPECT_NEAR(avoidance_heading(by_the_wall, config.max_turn - 0.01, walls, config), 0.0, 1e-9);
  // Standing across the corridor: no quarter turn.
  EXPECT_DOUBLE_EQ(avoidance_heading(by_the_wall, M_PI_2, walls, config), M_PI_2);
  // max_turn 0 keeps the heading; so does an empty field, and bad input.
  AvoidanceHeadingConfig keep;
  keep.max_turn = 0.0;
  EXPECT_DOUBLE_EQ(avoidance_heading(by_the_wall, 0.1, walls, keep), 0.1);
  EXPECT_DOUBLE_EQ(avoidance_heading(by_the_wall, 0.1, DistanceField{}, config), 0.1);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_DOUBLE_EQ(avoidance_heading({nan, 0.0}, 0.1, walls, config), 0.1);
  EXPECT_TRUE(std::isnan(avoidance_heading(by_the_wall, nan, walls, config)));
}

TEST(AvoidanceHeading, RejectsConfigsThatCannotWork) {
  AvoidanceHeadingConfig c;
  c.max_turn = -0.1;
  EXPECT_THROW(validate(c), std::invalid_argument);
  c.max_turn = 2.0;
  EXPECT_THROW(validate(c), std::invalid_argument);
  c.max_turn = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(validate(c), std::invalid_argument);
  c = {};
  c.reach = 0.0;
  EXPECT_THROW(validate(c), std::invalid_argument);
  EXPECT_NO_THROW(validate(AvoidanceHeadingConfig{}));
}

}  // namespace
}  // namespace stepaside::planning
