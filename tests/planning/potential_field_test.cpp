#include "planning/potential_field.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "planning/test_maps.hpp"

namespace stepaside::planning {
namespace {

using prediction::PredictedPerson;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(PotentialField, FollowsEquationsFiveToSeven) {
  PotentialField field;
  // Equation 7 with beta = 50, d0 = 1.5.
  EXPECT_NEAR(field.repulsive(0.5), 0.5 * 50.0 * std::pow(1.0 / 0.5 - 1.0 / 1.5, 2), 1e-9);
  EXPECT_EQ(field.repulsive(1.6), 0.0);
  EXPECT_TRUE(std::isinf(field.repulsive(0.0)));
  // The infeasible iso-line sits just outside the Go1's 0.36 m radius.
  EXPECT_NEAR(field.repulsive(field.min_clearance()), 90.0, 1e-6);
  EXPECT_GT(field.min_clearance(), 0.36);
  EXPECT_LT(field.min_clearance(), 0.42);
  // Walls reach only d0_static = 0.24 m from their cell centres, and their iso-line leaves the
  // Go1's 0.15 m half width, the half cell to the wall's face and a few centimetres.
  EXPECT_EQ(field.repulsive_static(0.4), 0.0);
  EXPECT_GT(field.repulsive(0.4), 0.0);
  EXPECT_NEAR(field.repulsive_static(field.min_static_clearance()), 90.0, 1e-6);
  EXPECT_GT(field.min_static_clearance(), 0.15 + 0.025 + 0.04);
  EXPECT_LT(field.min_static_clearance(), 0.15 + 0.025 + 0.07);

  // A wall at x >= 2 and the goal given at (-1, 1): U = U_att + U_rep on each cell (equation 5).
  OccupancyGrid known = test::open_map(-10.0, -10.0, 10.0, 10.0);
  test::fill(known, 2.0, -10.0, 10.0, 10.0);
  LocalCostmap costmap;
  costmap.update({0.0, 0.0}, &known, {}, {});
  field.compute(costmap, Eigen::Vector2d(-1.0, 1.0));
  EXPECT_EQ(field.goal().rule, GoalRule::kGiven);
  const Eigen::Vector2d x(1.025, 0.025);  // a cell centre ~1 m from the wall
  const Eigen::Vector2d near_wall(1.825, 0.025);  // 0.2 m from the wall's nearest cell centre
  const double d = costmap.static_field().distance(near_wall);
  EXPECT_NEAR(field.value(near_wall),
              0.5 * 1.0 * (near_wall - Eigen::Vector2d(-1.0, 1.0)).squaredNorm() + field.repulsive_static(d), 1e-3);
  EXPECT_GT(field.repulsive_static(d), 0.0);
  EXPECT_NEAR(field.value(x), field.attractive(x), 1e-3) << "1 m from a wall is beyond d0_static";
  EXPECT_NEAR(field.attractive({-1.0, 1.0}), 0.0, 1e-12);
  EXPECT_TRUE(field.feasible({1.0, 0.0}));
  EXPECT_TRUE(field.feasible({1.7, 0.0})) << "0.3 m from the wall: the robot fits side-on";
  EXPECT_FALSE(field.feasible({1.8, 0.0})) << "0.2 m from the wall";
  EXPECT_NEAR(field.value({1.425, 0.025}), field.attractive({1.425, 0.025}), 1e-3) << "0.6 m from the wall: no repulsion";
  EXPECT_FALSE(field.feasible({2.5, 0.0})) << "in the wall";
  EXPECT_FALSE(field.feasible({50.0, 0.0})) << "outside the grid";
  EXPECT_FALSE(field.feasible({kNaN, 0.0}));
  EXPECT_THROW(field.compute(costmap, Eigen::Vector2d(kNaN, 0.0)), std::invalid_argument);
}

TEST(PotentialField, PathsMayLeaveAFootprintThatReachedTheRobotButNotCrossOne) {
  LocalCostmap costmap;
  // A person standing 0.2 m from the robot, another 2 m to its left.
  const std::vector<PredictedPerson> people = {{1, {0.2, 0.0}, {0.0, 0.0}}, {2, {0.0, 2.0}, {0.0, 0.0}}};
  costmap.update({0.0, 0.0}, nullptr, {}, people);
  PotentialField field;
  field.compute(costmap, Eigen::Vector2d(0.0, 0.0));
  ASSERT_FALSE(field.feasible({0.0, 0.0}));
  EXPECT_TRUE(field.path_feasible({0.0, 0.0}, {-1.5, 0.0})) << "stepping out, away from person 1";
  EXPECT_FALSE(field.path_feasible({0.0, 0.0}, {1.5, 0.0})) << "through person 1";
  ASSERT_TRUE(field.feasible({-0.5, 1.0}));
  EXPECT_FALSE(field.path_feasible({-0.5, 1.0}, {0.5, 3.0})) << "from a feasible cell through person 2";
  EXPECT_TRUE(field.path_feasible({-0.5, 1.0}, {-1.5, 3.0})) << "past person 2";
  EXPECT_FALSE(field.path_feasible({-1.0, 0.0}, {kNaN, 0.0}));
}

class GoalRuleTest : public ::testing::Test {
 protected:
  AvoidanceGoal place(const std::vector<PredictedPerson>& people, const OccupancyGrid* known = nullptr) {
    costmap_.update({0.0, 0.0}, known, {}, people);
    field_.compute(costmap_, people);
    return field_.goal();
  }
  LocalCostmap costmap_;
  PotentialField field_;
};

TEST_F(GoalRuleTest, HeadOnStepsToTheRobotsRightAndBack) {
  const AvoidanceGoal goal = place({{1, {5.0, 0.0}, {-1.3, 0.0}}});
  EXPECT_EQ(goal.rule, GoalRule::kBeside);
  EXPECT_NEAR(goal.position.y(), -1.5, 1e-9);  // the robot's right, facing the person
  EXPECT_NEAR(goal.position.x(), -0.5, 1e-9);  // and back along the person's motion
  EXPECT_NEAR(field_.attractive(goal.position), 0.0, 1e-12);
}

TEST_F(GoalRuleTest, StaysOnTheSideTheRobotIsAlreadyOn) {
  const AvoidanceGoal goal = place({{1, {5.0, -0.6}, {-1.3, 0.0}}});
  EXPECT_EQ(goal.rule, GoalRule::kBeside);
  EXPECT_NEAR(goal.position.y(), -0.6 + 1.5, 1e-9);  // left of the path it is already left of
}

TEST_F(GoalRuleTest, AWallOnTheRightSendsTheGoalLeft) {
  OccupancyGrid known = test::open_map(-10.0, -10.0, 10.0, 10.0);
  test::fill(known, -10.0, -10.0, 10.0, -1.0);
  const AvoidanceGoal goal = place({{1, {5.0, 0.0}, {-1.3, 0.0}}}, &known);
  EXPECT_EQ(goal.rule, GoalRule::kMirrorSide);
  EXPECT_GT(goal.position.y(), 1.0);
}

TEST_F(GoalRuleTest, ANarrowCorridorRetreatsAlongIt) {
  // Walls 0.8 m either side of the robot: no room to step aside.
  OccupancyGrid known = test::open_map(-10.0, -10.0, 10.0, 10.0);
  test::fill(known, -10.0, -10.0, 10.0, -0.8);
  test::fill(known, -10.0, 0.8, 10.0, 10.0);
  const AvoidanceGoal goal = place({{1, {8.0, 0.0}, {-1.3, 0.0}}}, &known);
  EXPECT_EQ(goal.rule, GoalRule::kRetreat);
  EXPECT_NEAR(goal.position.x(), -2.0, 1e-9);
  EXPECT_NEAR(goal.position.y(), 0.0, 1e-9);
}

TEST_F(GoalRuleTest, ACorridorWithRoomBesideStepsToTheWallInsteadOfRetreating) {
  // The paper's 2.2 m corridor (Fig. 6): no room for a full 1.5 m side step on either side,
  // but enough to stand by the wall and let the person pass.
  OccupancyGrid known = test::open_map(-10.0, -10.0, 10.0, 10.0);
  test::fill(known, -10.0, -10.0, 10.0, -1.1);
  test::fill(known, -10.0, 1.1, 10.0, 10.0);
  const AvoidanceGoal goal = place({{1, {5.0, 0.15}, {-1.3, 0.0}}}, &known);
  EXPECT_EQ(goal.rule, GoalRule::kSideAsRoomAllows) << to_string(goal.rule);
  // To the robot's right (away from the person's line at y = 0.15), as far as feasible.
  // Up to the wall, where the static barrier is still low: the Go1 side-on keeps ~0.13 m.
  // (The field measures to the wall's cell centres, 0.025 m inside it.)
  EXPECT_LT(goal.position.y(), -0.8);
  EXPECT_GE(goal.position.y(), -1.125 + field_.min_static_clearance());
  EXPECT_NEAR(goal.position.x(), -0.5, 1e-9);  // and the same step back along the motion
  EXPECT_GE(0.15 - goal.position.y(), field_.config().goal.min_side_clearance);
}

TEST_F(GoalRuleTest, ACorridorStepsToTheWallAwayFromThePersonsLine) {
  // The person walks 0.4 m right of the robot's line (their own left): the robot's right has
  // less room from their path than its left.
  OccupancyGrid known = test::open_map(-10.0, -10.0, 10.0, 10.0);
  test::fill(known, -10.0, -10.0, 10.0, -1.1);
  test::fill(known, -10.0, 1.1, 10.0, 10.0);
  const AvoidanceGoal goal = place({{1, {5.0, -0.4}, {-1.3, 0.0}}}, &known);
  EXPECT_EQ(goal.rule, GoalRule::kSideAsRoomAllows);
  EXPECT_GT(goal.position.y(), 0.55);
}

TEST_F(GoalRuleTest, AnEncounterKeepsItsSideAndItsPlaceAlongThePath) {
  OccupancyGrid known = test::open_map(-10.0, -10.0, 10.0, 10.0);
  test::fill(known, -10.0, -10.0, 10.0, -1.1);
  test::fill(known, -10.0, 1.1, 10.0, 10.0);
  const std::vector<PredictedPerson> people = {{1, {8.0, 0.0}, {-1.3, 0.0}}};
  // On the person's line the robot keeps right (y < 0) by default...
  const AvoidanceGoal first = place(people, &known);
  ASSERT_LT(first.position.y(), -0.6);
  // ...but an encounter that started on the left stays there, and a goal that stepped back
  // 0.5 m keeps that place as the robot walks towards it.
  costmap_.update({-0.3, 0.1}, &known, {}, people);
  field_.compute(costmap_, people, AvoidanceGoal{{-0.5, 0.75}, GoalRule::kSideAsRoomAllows});
  EXPECT_GT(field_.goal().position.y(), 0.6) << to_string(field_.goal().rule);
  EXPECT_NEAR(field_.goal().position.x(), -0.5, 1e-9);
  // Without the previous goal the same robot position would step back again, from itself, and
  // so it does after a retreat: a retreat's place anchors nothing.
  field_.compute(costmap_, people);
  EXPECT_NEAR(field_.goal().position.x(), -0.8, 1e-9);
  field_.compute(costmap_, people, AvoidanceGoal{{-2.3, 0.1}, GoalRule::kRetreat});
  EXPECT_NEAR(field_.goal().position.x(), -0.8, 1e-9);
}

TEST_F(GoalRuleTest, ARobotAlreadyByTheWallStaysThereInsteadOfRetreating) {
  // The robot stands closer to the wall than a goal may lie (the TEB's footprint fits there):
  // the side step is its own lateral place or a little less, not a retreat down the corridor.
  OccupancyGrid known = test::open_map(-10.0, -10.0, 10.0, 10.0);
  test::fill(known, -10.0, -10.0, 10.0, -1.1);
  test::fill(known, -10.0, 1.1, 10.0, 10.0);
  const std::vector<PredictedPerson> people = {{1, {8.0, 0.0}, {-1.3, 0.0}}};
  // 0.205 m from the wall's face, side-on: the avoidance point's place by a wall (0.204 m).
  costmap_.update({0.0, -0.895}, &known, {}, people);
  ASSERT_GT(field_.repulsive_static(costmap_.static_field().distance({0.0, -0.895})), field_.config().goal.max_potential);
  field_.compute(costmap_, people);
  EXPECT_EQ(field_.goal().rule, GoalRule::kSideAsRoomAllows) << to_string(field_.goal().rule);
  EXPECT_LT(field_.goal().position.y(), -0.7);
  EXPECT_GE(field_.goal().position.y(), -0.895 - 1e-9);
}

TEST_F(GoalRuleTest, AnEncounterKeepsItsSideWhenOnlyAShorterStepFitsThere) {
  // The previous goal was on the robot's left; a full step there is no longer reachable (here:
  // nothing beyond y = 1.2 is), a shorter one is, and the full step right is. The side stays.
  const std::vector<PredictedPerson> people = {{1, {5.0, 0.0}, {-1.3, 0.0}}};
  const auto reachable = [](const Eigen::Vector2d& x) { return x.y() < 1.2; };
  const AvoidanceGoal left{{-0.5, 1.5}, GoalRule::kMirrorSide};
  const AvoidanceGoal kept = place_avoidance_goal({0.0, 0.0}, people, {}, reachable, left);
  EXPECT_EQ(kept.rule, GoalRule::kSideAsRoomAllows) << to_string(kept.rule);
  EXPECT_GT(kept.position.y(), 0.6);
  EXPECT_LT(kept.position.y(), 1.2);
  // A new encounter (no previous goal) takes the full step right instead.
  const AvoidanceGoal fresh = place_avoidance_goal({0.0, 0.0}, people, {}, reachable, std::nullopt);
  EXPECT_EQ(fresh.rule, GoalRule::kBeside);
  EXPECT_NEAR(fresh.position.y(), -1.5, 1e-9);
}

TEST_F(GoalRuleTest, AFarPersonsHeadingDoesNotRuleOutTheStepToTheWall) {
  // In a 2.2 m corridor the robot can stand at |y| <= 0.76; the nearest person walks the centre
  // line and leaves room there. A second person 11 m away walks toward the robot's wall by 1.2
  // degrees: their whole line would pass 0.52 m from the goal, their next 5 s of walking ends
  // 5 m short of it. Measured against the whole line, that ruled out the side step and the
  // robot retreated down the corridor. (The other side is out of reach: the way there crosses
  // the nearest person's footprint.)
  const auto reachable = [](const Eigen::Vector2d& x) { return x.y() >= -0.76 && x.y() <= 0.0; };
  const double heading = -1.2 * std::numbers::pi / 180.0;
  const std::vector<PredictedPerson> people = {
      {1, {4.0, 0.0}, {-1.3, 0.0}},
      {2, {11.0, 0.0}, {-1.3 * std::cos(heading), 1.3 * std::sin(heading)}}};
  const AvoidanceGoal goal = place_avoidance_goal({0.0, -0.5}, people, {}, reachable);
  EXPECT_EQ(goal.rule, GoalRule::kSideAsRoomAllows) << to_string(goal.rule);
  EXPECT_LT(goal.position.y(), -0.7);
  // Counted over a horizon that reaches the robot, the far person's path leaves too little room.
  AvoidanceGoalConfig whole_line;
  whole_line.path_horizon = 20.0;
  EXPECT_EQ(place_avoidance_goal({0.0, -0.5}, people, whole_line, reachable).rule, GoalRule::kRetreat);
  // With no horizon at all the nearest person's line still counts whole: in a 1 m corridor the
  // robot retreats from someone 8 m away instead of stepping 0.5 m aside into their path.
  AvoidanceGoalConfig no_horizon;
  no_horizon.path_horizon = 0.0;
  const auto narrow = [](const Eigen::Vector2d& x) { return std::abs(x.y()) <= 0.5; };
  const std::vector<PredictedPerson> one = {{1, {8.0, 0.0}, {-1.3, 0.0}}};
  EXPECT_EQ(place_avoidance_goal({0.0, 0.0}, one, no_horizon, narrow).rule, GoalRule::kRetreat);
}

TEST_F(GoalRuleTest, AKeptPlaceOutOfReachFallsBackToAStepFromTheRobot) {
  // The encounter's goal lies 1.1 m back, and from where the robot stands now only a goal
  // within 0.8 m is reachable (a footprint that reached the robot can only be left straight
  // out). The robot steps straight out from where it is, on the same side, instead of giving up
  // (and not retreat_distance back from it: repeated each cycle, that walked it down the wall).
  const std::vector<PredictedPerson> people = {{1, {5.0, 0.0}, {-1.3, 0.0}}};
  const Eigen::Vector2d robot(0.0, -0.3);
  const auto reachable = [&](const Eigen::Vector2d& x) { return (x - robot).norm() <= 0.8 && x.y() >= -1.0; };
  const AvoidanceGoal previous{{-1.1, -0.9}, GoalRule::kSideAsRoomAllows};
  const AvoidanceGoal goal = place_avoidance_goal(robot, people, {}, reachable, previous);
  EXPECT_EQ(goal.rule, GoalRule::kSideAsRoomAllows) << to_string(goal.rule);
  EXPECT_LT(goal.position.y(), -0.6);  // the same side, min_side_clearance from the path
  EXPECT_NEAR(goal.position.x(), 0.0, 1e-9);  // level with the robot
}

TEST_F(GoalRuleTest, ACycleWithNothingReachableDoesNotSetTheSideStepBack) {
  const std::vector<PredictedPerson> people = {{1, {5.0, 0.0}, {-1.3, 0.0}}};
  const auto anything = [](const Eigen::Vector2d&) { return true; };
  const auto nothing = [](const Eigen::Vector2d&) { return false; };
  std::optional<AvoidanceGoal> previous;
  const AvoidanceGoal first = place_avoidance_goal({0.0, 0.0}, people, {}, anything, previous);
  ASSERT_EQ(first.rule, GoalRule::kBeside);
  ASSERT_NEAR(first.position.x(), -0.5, 1e-9);
  previous = previous_for_next_cycle(previous, first);
  // One cycle finds nothing reachable (past the side's hold, side_switch_cycles): the goal is
  // the robot, and the side step is kept.
  AvoidanceGoalConfig no_hold;
  no_hold.side_switch_cycles = 0;
  const AvoidanceGoal stuck = place_avoidance_goal({-0.2, -0.5}, people, no_hold, nothing, previous);
  ASSERT_EQ(stuck.rule, GoalRule::kUnreachable);
  previous = previous_for_next_cycle(previous, stuck);
  ASSERT_TRUE(previous);
  EXPECT_EQ(previous->rule, GoalRule::kBeside);
  // The next cycle's side step keeps the first one's place along the motion, instead of stepping
  // back another retreat_distance from where the robot now is.
  const AvoidanceGoal next = place_avoidance_goal({-0.3, -0.9}, people, {}, anything, previous);
  EXPECT_NEAR(next.position.x(), -0.5, 1e-9) << to_string(next.rule);
  EXPECT_NEAR(place_avoidance_goal({-0.3, -0.9}, people, {}, anything, stuck).position.x(), -0.8, 1e-9);
}

TEST_F(GoalRuleTest, AnEncounterGivesUpItsSideOnlyOnceItStaysOutOfReach) {
  // The encounter steps to the robot's right; now only the left is reachable. The right's goal
  // is kept for side_switch_cycles - 1 cycles (a heading estimate that wobbles puts a side out
  // of reach for a cycle or two), then the step goes to the left.
  const std::vector<PredictedPerson> people = {{1, {5.0, 0.0}, {-1.3, 0.0}}};
  const Eigen::Vector2d robot(0.0, -0.3);
  const auto left_only = [](const Eigen::Vector2d& x) { return x.y() > 0.0; };
  const AvoidanceGoalConfig config;
  ASSERT_GE(config.side_switch_cycles, 2);
  std::optional<AvoidanceGoal> previous = AvoidanceGoal{{-0.5, -1.5}, GoalRule::kBeside};
  for (int k = 1; k < config.side_switch_cycles; ++k) {
    const AvoidanceGoal held = place_avoidance_goal(robot, people, config, left_only, previous);
    EXPECT_EQ(held.position, Eigen::Vector2d(-0.5, -1.5)) << "cycle " << k;
    EXPECT_EQ(held.rule, GoalRule::kBeside);
    EXPECT_EQ(held.held_cycles, k);
    previous = previous_for_next_cycle(previous, held);
  }
  const AvoidanceGoal switched = place_avoidance_goal(robot, people, config, left_only, previous);
  EXPECT_EQ(switched.rule, GoalRule::kMirrorSide) << to_string(switched.rule);
  EXPECT_GT(switched.position.y(), 1.0);
  EXPECT_EQ(switched.held_cycles, 0);
  // A side back within reach during the hold is kept, and the count starts again.
  const auto anything = [](const Eigen::Vector2d&) { return true; };
  const AvoidanceGoal back =
      place_avoidance_goal(robot, people, config, anything, AvoidanceGoal{{-0.5, -1.5}, GoalRule::kBeside, 3});
  EXPECT_LT(back.position.y(), -1.0);
  EXPECT_EQ(back.held_cycles, 0);
}

TEST_F(GoalRuleTest, TheSideStepFollowsAnAvoidancePointThatStaysAcrossThePersonsLine) {
  // Someone catching up from behind (walking +x at y = 0.1): the encounter stepped left, and
  // x* has since been chosen on the right. For side_follow_cycles - 1 cycles the side step
  // stays left; then it goes right, where x* is, and the count starts again.
  const std::vector<PredictedPerson> people = {{1, {-3.0, 0.1}, {1.5, 0.0}}};
  const Eigen::Vector2d robot(0.0, 0.05);
  const auto anything = [](const Eigen::Vector2d&) { return true; };
  const AvoidanceGoalConfig config;
  ASSERT_GE(config.side_follow_cycles, 2);
  const Eigen::Vector2d right_point(-0.1, -0.86);
  std::optional<AvoidanceGoal> previous = AvoidanceGoal{{0.5, 1.6}, GoalRule::kBeside};
  for (int k = 1; k < config.side_follow_cycles; ++k) {
    const AvoidanceGoal kept = place_avoidance_goal(robot, people, config, anything, previous, right_point);
    EXPECT_GT(kept.position.y(), 1.0) << "cycle " << k;
    EXPECT_EQ(kept.other_side_cycles, k);
    previous = previous_for_next_cycle(previous, kept);
  }
  const AvoidanceGoal followed = place_avoidance_goal(robot, people, config, anything, previous, right_point);
  EXPECT_LT(followed.position.y(), -1.0) << to_string(followed.rule);
  EXPECT_EQ(followed.other_side_cycles, 0);
  // x* back on the goal's side, or across by no more than side_tie (on the line, where the
  // robot stands), resets the count.
  const AvoidanceGoal agreed =
      place_avoidance_goal(robot, people, config, anything, AvoidanceGoal{{0.5, 1.6}, GoalRule::kBeside, 0, {}, 1},
                           Eigen::Vector2d(0.0, 0.8));
  EXPECT_GT(agreed.position.y(), 1.0);
  EXPECT_EQ(agreed.other_side_cycles, 0);
  const AvoidanceGoal on_line =
      place_avoidance_goal(robot, people, config, anything, AvoidanceGoal{{0.5, 1.6}, GoalRule::kBeside, 0, {}, 1},
                           Eigen::Vector2d(0.0, 0.05));
  EXPECT_GT(on_line.position.y(), 1.0);
  EXPECT_EQ(on_line.other_side_cycles, 0);
  // Without an x* the side step keeps its side.
  EXPECT_GT(place_avoidance_goal(robot, people, config, anything, previous).position.y(), 1.0);
}

TEST_F(GoalRuleTest, SlowPeoplePushAwayAndDepartingPeopleDoNotPull) {
  const AvoidanceGoal away = place({{1, {0.5, 0.0}, {0.0, 0.0}}});
  EXPECT_EQ(away.rule, GoalRule::kBeside);
  EXPECT_NEAR(away.position.x(), -1.0, 1e-9);  // to 1.5 m from the standing person
  const AvoidanceGoal none = place({{1, {3.0, 0.0}, {1.3, 0.0}}, {2, {kNaN, 0.0}, {0.0, 0.0}}});
  EXPECT_EQ(none.rule, GoalRule::kNoPeople);
  EXPECT_EQ(none.position, Eigen::Vector2d(0.0, 0.0));
  EXPECT_STRNE(to_string(none.rule), "unknown");
}

TEST(PotentialField, RejectsAConfigThatCannotWork) {
  PotentialFieldConfig config;
  config.d0 = 0.0;
  EXPECT_THROW(PotentialField{config}, std::invalid_argument);
  config = {};
  config.alpha = -1.0;
  EXPECT_THROW(PotentialField{config}, std::invalid_argument);
  config = {};
  config.goal.goal_clearance = kNaN;
  EXPECT_THROW(PotentialField{config}, std::invalid_argument);
  config = {};
  config.goal.side_switch_cycles = -1;
  EXPECT_THROW(PotentialField{config}, std::invalid_argument);
  config = {};
  config.goal.side_follow_cycles = 0;
  EXPECT_THROW(PotentialField{config}, std::invalid_argument);
}

}  // namespace
}  // namespace stepaside::planning
