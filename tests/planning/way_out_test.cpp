#include "planning/way_out.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace stepaside::planning {
namespace {

using prediction::PredictedPerson;

const auto kAnywhere = [](const Eigen::Vector2d&) { return true; };

TEST(ClosestApproach, IsExactWhileWalkingAndWhileStanding) {
  const Eigen::Vector2d origin(0.0, 0.0);
  // Standing: a person walking past 1 m to the side comes within 1 m, at t = 2 s.
  const std::vector<PredictedPerson> past = {{1, {-2.0, 1.0}, {1.0, 0.0}}};
  EXPECT_NEAR(closest_approach(origin, origin, 0.8, past, 3.0), 1.0, 1e-12);
  // ... but not within a horizon that ends before they are abreast.
  EXPECT_NEAR(closest_approach(origin, origin, 0.8, past, 1.0), std::sqrt(2.0), 1e-12);
  // Walking 1 m to the right first: 2 m from their line by then, so 2 m.
  EXPECT_NEAR(closest_approach(origin, {0.0, -1.0}, 0.8, past, 3.0), 2.0, 1e-12);
  // Head-on along one line: they meet.
  const std::vector<PredictedPerson> head_on = {{1, {3.0, 0.0}, {-1.0, 0.0}}};
  EXPECT_NEAR(closest_approach(origin, {1.0, 0.0}, 0.8, head_on, 3.0), 0.0, 1e-12);
  // Walking away from a slower follower: the start is the closest while the robot walks
  // (1.25 s), then they catch up with it standing: at 3 s, 0.5 m; by 4 s, they reach it.
  const std::vector<PredictedPerson> slow = {{1, {-1.0, 0.0}, {0.5, 0.0}}};
  EXPECT_NEAR(closest_approach(origin, {1.0, 0.0}, 0.8, slow, 1.25), 1.0, 1e-12);
  EXPECT_NEAR(closest_approach(origin, {1.0, 0.0}, 0.8, slow, 3.0), 0.5, 1e-12);
  EXPECT_NEAR(closest_approach(origin, {1.0, 0.0}, 0.8, slow, 6.0), 0.0, 1e-12);
  // A horizon that ends while the robot still walks: only the walk counts. Walking 1 m toward
  // a person standing 2 m ahead, it is 1.2 m from them at 1 s.
  const std::vector<PredictedPerson> standing = {{1, {2.0, 0.0}, {0.0, 0.0}}};
  EXPECT_NEAR(closest_approach(origin, {1.0, 0.0}, 0.8, standing, 1.0), 1.2, 1e-12);
  EXPECT_EQ(closest_approach(origin, origin, 0.8, {}, 3.0), std::numeric_limits<double>::infinity());
}

// The case that made the fallback look at motion: someone 1.5 m behind, walking the robot's
// way faster than it can (crowd_replay, full perception). Fleeing ahead keeps the robot in their
// lane until they reach it; stepping aside leaves it beside them.
TEST(WayOut, SomeoneCatchingUpIsLeftBesideTheirLaneNotFledAhead) {
  const Eigen::Vector2d robot(0.0, 0.0);
  const std::vector<PredictedPerson> follower = {{1, {-1.5, -0.1}, {1.4, 0.0}}};
  const WayOutOptions options;
  EXPECT_LT(closest_approach(robot, {1.0, 0.0}, options.speed, follower, options.horizon), 0.2);
  // Straight away from where they stand is +x: tried first, and not taken.
  const std::optional<WayOut> out = way_out(robot, 0.0, follower, kAnywhere, std::nullopt, options);
  ASSERT_TRUE(out.has_value());
  EXPECT_GT(out->point.y(), 0.9) << out->point.transpose();  // away from their lane, to the left
  EXPECT_NEAR(out->point.norm(), options.distance, 1e-12);
  EXPECT_GT(out->closest_approach, 0.8);
}

// Between two people coming from behind, nearer the one on its left: the way out is beyond
// the other one's lane, where the room is; mirrored, the other way.
TEST(WayOut, BetweenTwoLanesTheSideWithRoomWins) {
  const Eigen::Vector2d robot(0.0, 0.0);
  const std::vector<PredictedPerson> two = {{1, {-3.0, -0.45}, {1.3, 0.0}}, {2, {-3.0, 0.25}, {1.3, 0.0}}};
  const std::optional<WayOut> out = way_out(robot, 0.0, two, kAnywhere, std::nullopt, WayOutOptions{});
  ASSERT_TRUE(out.has_value());
  EXPECT_GT(out->point.y(), 0.9) << out->point.transpose();
  EXPECT_NEAR(out->closest_approach, 0.75, 1e-9);
  const std::vector<PredictedPerson> mirrored = {{1, {-3.0, 0.45}, {1.3, 0.0}}, {2, {-3.0, -0.25}, {1.3, 0.0}}};
  const std::optional<WayOut> other = way_out(robot, 0.0, mirrored, kAnywhere, std::nullopt, WayOutOptions{});
  ASSERT_TRUE(other.has_value());
  EXPECT_LT(other->point.y(), -0.9) << other->point.transpose();
}

TEST(WayOut, SkipsWhatIsNotPassableAndNeedsSomeoneToAvoid) {
  const Eigen::Vector2d robot(0.0, 0.0);
  const std::vector<PredictedPerson> follower = {{1, {-1.5, 0.0}, {1.4, 0.0}}};
  const WayOutOptions options;
  // A wall on the left (y > 0.5): the right.
  const auto no_left = [](const Eigen::Vector2d& p) { return p.y() < 0.5; };
  const std::optional<WayOut> right = way_out(robot, 0.0, follower, no_left, std::nullopt, options);
  ASSERT_TRUE(right.has_value());
  EXPECT_LT(right->point.y(), -0.9) << right->point.transpose();
  // Nothing passable, or nobody known: no way out.
  EXPECT_FALSE(way_out(robot, 0.0, follower, [](const Eigen::Vector2d&) { return false; }, std::nullopt, options));
  EXPECT_FALSE(way_out(robot, 0.0, {}, kAnywhere, std::nullopt, options));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<PredictedPerson> unknown = {{1, {nan, 0.0}, {1.0, 0.0}}, {2, {1.0, 0.0}, {nan, 0.0}}};
  EXPECT_FALSE(way_out(robot, 0.0, unknown, kAnywhere, std::nullopt, options));
}

// With every way clear enough, the first direction wins, unless the previous point is nearer
// another one (equation 8's H).
TEST(WayOut, AmongWaysClearEnoughTheFirstOrTheNearestToThePreviousPoint) {
  const Eigen::Vector2d robot(0.0, 0.0);
  const std::vector<PredictedPerson> far = {{1, {-20.0, 0.0}, {0.0, 0.0}}};
  WayOutOptions options;
  const std::optional<WayOut> first = way_out(robot, 0.3, far, kAnywhere, std::nullopt, options);
  ASSERT_TRUE(first.has_value());
  EXPECT_NEAR(first->point.x(), std::cos(0.3), 1e-12);
  EXPECT_NEAR(first->point.y(), std::sin(0.3), 1e-12);
  const std::optional<WayOut> kept = way_out(robot, 0.3, far, kAnywhere, Eigen::Vector2d(0.0, -1.0), options);
  ASSERT_TRUE(kept.has_value());
  EXPECT_LT(kept->point.y(), -0.9) << kept->point.transpose();
}

}  // namespace
}  // namespace stepaside::planning
