#include "planning/avoidance_point_selector.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <vector>

#include "planning/test_maps.hpp"
#include "prediction/conflict_risk.hpp"

namespace stepaside::planning {
namespace {

using prediction::PredictedPerson;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One avoidance step as the pipeline will run it: fuse, field, select.
struct Scene {
  OccupancyGrid known = test::open_map(-10.0, -10.0, 10.0, 10.0);
  std::vector<PredictedPerson> people;
  Eigen::Vector2d robot = Eigen::Vector2d::Zero();
  double robot_yaw = 0.0;
  std::vector<Eigen::Vector2d> came_from;
  std::optional<Eigen::Vector2d> stopping_point;
  std::optional<Eigen::Vector2d> previous_point;
  AvoidancePointConfig config;
  LocalCostmap costmap;
  PotentialField field;

  AvoidanceChoice run() {
    costmap.update(robot, &known, {}, people);
    field.compute(costmap, people);
    AvoidanceRequest request;
    request.robot = robot;
    request.robot_yaw = robot_yaw;
    request.came_from = came_from;
    request.stopping_point = stopping_point;
    request.previous_point = previous_point;
    request.people = people;
    return AvoidancePointSelector(config).select(costmap, field, request);
  }
};

// Every chosen point must be feasible and reachable by the returned path.
void expect_reachable(const Scene& scene, const AvoidanceChoice& choice) {
  ASSERT_EQ(choice.outcome, AvoidanceOutcome::kSelected) << choice.message;
  ASSERT_GE(choice.best, 0);
  EXPECT_TRUE(scene.field.feasible(choice.point));
  ASSERT_GE(choice.path.size(), 1u);
  EXPECT_EQ(choice.path.front(), scene.robot);
  EXPECT_EQ(choice.path.back(), choice.point);
  for (size_t i = 1; i < choice.path.size(); ++i)
    EXPECT_TRUE(scene.field.path_feasible(choice.path[i - 1], choice.path[i]));
  for (const AvoidanceCandidate& c : choice.candidates) EXPECT_LE(c.score, choice.candidates[choice.best].score);
}

TEST(AvoidanceScene, HeadOnPersonTowardsAStationaryRobotStepsAsideAwayFromThePath) {
  Scene scene;
  scene.people = {{1, {5.0, 0.0}, {-1.3, 0.0}}};
  const AvoidanceChoice choice = scene.run();
  expect_reachable(scene, choice);
  EXPECT_LT(choice.point.y(), -1.0) << choice.message;  // off the person's path, to the robot's right
  EXPECT_LT(choice.point.x(), 1.0);                      // not towards the person
  EXPECT_GT(choice.point.x(), -1.5);
  EXPECT_GT(choice.candidates.size(), 100u);
  EXPECT_GT(choice.rejected_infeasible + choice.rejected_path, 0);
}

TEST(AvoidanceScene, TwoPeopleFromOppositeSidesPicksTheGapThatStaysFree) {
  // One from the left, one from the right, both crossing 0.8 m ahead of the robot: the space
  // behind it stays free.
  Scene scene;
  scene.people = {{1, {0.8, 4.0}, {0.0, -1.3}}, {2, {0.8, -4.0}, {0.0, 1.3}}};
  const AvoidanceChoice choice = scene.run();
  expect_reachable(scene, choice);
  EXPECT_LT(choice.point.x(), -0.4) << choice.message;
  EXPECT_LT(std::abs(choice.point.y()), 1.0);
}

TEST(AvoidanceScene, AWallOnOneSidePicksTheOpenSide) {
  Scene scene;
  test::fill(scene.known, -10.0, -10.0, 10.0, -1.0);  // wall 1 m to the robot's right
  scene.people = {{1, {5.0, 0.0}, {-1.3, 0.0}}};
  const AvoidanceChoice choice = scene.run();
  expect_reachable(scene, choice);
  EXPECT_EQ(scene.field.goal().rule, GoalRule::kMirrorSide);
  EXPECT_GT(choice.point.y(), 1.0) << choice.message;
}

// Staying put is where the robot comes to rest. Walking at 1 m/s toward a post it was steering
// round, it cannot stay where it is, and braking straight ahead would carry it into the post
// (crowd_replay, bench seed 4: x* at the robot, and the TEB braked into a lamp post).
TEST(AvoidanceScene, AWalkingRobotStaysOnlyWhereItCanStop) {
  Scene standing;
  EXPECT_EQ(standing.run().point, standing.robot) << "nobody near: a standing robot stays";

  Scene walking;
  walking.stopping_point = Eigen::Vector2d(0.56, 0.0);
  const auto stays_at = [](const AvoidanceChoice& choice, const Eigen::Vector2d& x) {
    return std::any_of(choice.candidates.begin(), choice.candidates.end(),
                       [&](const AvoidanceCandidate& c) { return c.position == x; });
  };
  const AvoidanceChoice free_ahead = walking.run();
  expect_reachable(walking, free_ahead);
  EXPECT_TRUE(stays_at(free_ahead, *walking.stopping_point)) << "staying is where braking brings it";
  EXPECT_FALSE(stays_at(free_ahead, walking.robot)) << "not where it walks now";

  test::fill(walking.known, 0.7, -0.1, 0.9, 0.1);  // a post 0.7 m ahead: the stop is too close to it
  const AvoidanceChoice post_ahead = walking.run();
  expect_reachable(walking, post_ahead);
  EXPECT_FALSE(walking.field.feasible(*walking.stopping_point));
  EXPECT_FALSE(stays_at(post_ahead, *walking.stopping_point));
  EXPECT_FALSE(stays_at(post_ahead, walking.robot));
  EXPECT_GT((post_ahead.point - Eigen::Vector2d(0.8, 0.0)).norm(), 0.5) << post_ahead.message;
}

// A robot backing up by the corridor wall chose last cycle to stay, at its stopping point then.
// This cycle its stopping point lies further back; the last x* still competes, and it wins:
// without it, x* was the new stopping point each cycle and the robot backed away in front of
// the people for 8 s (corridor_multi, truth perception, bench seed 5).
TEST(AvoidanceScene, ARobotThatChoseToStayKeepsItsPointRatherThanItsNextStoppingPoint) {
  Scene scene;
  test::fill(scene.known, -10.0, -10.0, 10.0, -1.1);  // the paper's 2.2 m corridor
  test::fill(scene.known, -10.0, 1.1, 10.0, 10.0);
  scene.robot = {0.0, -0.84};
  scene.stopping_point = Eigen::Vector2d(-0.3, -0.84);  // backing up at 0.6 m/s
  scene.previous_point = Eigen::Vector2d(-0.05, -0.84);
  scene.people = {{1, {3.0, 0.1}, {-1.0, 0.0}}};
  const AvoidanceChoice kept = scene.run();
  expect_reachable(scene, kept);
  EXPECT_EQ(kept.point, *scene.previous_point) << kept.message;

  // A previous x* that has turned infeasible (the person's footprint covers it) is no candidate.
  scene.previous_point = Eigen::Vector2d(1.0, 0.1);
  ASSERT_FALSE(scene.field.feasible(*scene.previous_point));
  const AvoidanceChoice moved = scene.run();
  expect_reachable(scene, moved);
  for (const AvoidanceCandidate& c : moved.candidates) EXPECT_NE(c.position, *scene.previous_point);
}

TEST(AvoidanceScene, NarrowCorridorWithAPersonComingRetreatsAlongTheCorridor) {
  Scene scene;
  test::fill(scene.known, -10.0, -10.0, 10.0, -0.8);  // a 1.6 m corridor along x
  test::fill(scene.known, -10.0, 0.8, 10.0, 10.0);
  // 8 m away the person's 6.5 m footprint has not reached the robot: a selected retreat.
  scene.people = {{1, {8.0, 0.0}, {-1.3, 0.0}}};
  const AvoidanceChoice choice = scene.run();
  expect_reachable(scene, choice);
  EXPECT_LT(choice.point.x(), -1.0) << choice.message;  // backed away from the person
  EXPECT_LT(std::abs(choice.point.y()), 0.45);          // inside the corridor
  // 5 m away it has: the corridor is infeasible as far as the robot could escape, and the
  // fallback backs it down the corridor along the way it came.
  scene.people = {{1, {5.0, 0.0}, {-1.3, 0.0}}};
  scene.came_from = {{-3.0, 0.0}, {-1.5, 0.0}};
  const AvoidanceChoice fallback = scene.run();
  EXPECT_EQ(fallback.outcome, AvoidanceOutcome::kFallbackRetreatAlongPath) << fallback.message;
  EXPECT_LE(fallback.point.x(), -1.0 + 1e-9);
  EXPECT_LT(std::abs(fallback.point.y()), 0.45);
}

TEST(AvoidanceScene, InTheCorridorTheRobotStandsByTheWallRatherThanBackingAway) {
  // The paper's 2.2 m corridor (Fig. 6), a person 6 m ahead walking at the robot along the centre
  // line, and again 3 m ahead: both times x* is by a wall, out of the person's path, and not
  // a retreat down the corridor in front of them.
  for (const double ahead : {6.0, 3.0}) {
    Scene scene;
    test::fill(scene.known, -10.0, -10.0, 10.0, -1.1);
    test::fill(scene.known, -10.0, 1.1, 10.0, 10.0);
    scene.people = {{1, {ahead, 0.0}, {-1.3, 0.0}}};
    const AvoidanceChoice choice = scene.run();
    expect_reachable(scene, choice);
    EXPECT_GT(std::abs(choice.point.y()), 0.6) << "ahead " << ahead << ": " << choice.message;
    EXPECT_GT(choice.point.x(), -1.0) << "ahead " << ahead << ": " << choice.message;
    EXPECT_GE(scene.costmap.static_field().distance(choice.point), scene.field.min_static_clearance());
  }
}

TEST(AvoidanceScene, ByTheCorridorWallTheRobotHoldsItsPlaceAsAPersonSwervesAway) {
  // The robot already stands by the wall of the 2.2 m corridor; the person coming along the
  // centre line swerves a little away from it (0.1 m/s), so their swept footprint angles away
  // down the corridor. Uncapped, the people's 1/d^2 repulsion was the whole of Q here and x*
  // went metres back along the wall for centimetres more distance; capped, it stays near.
  Scene scene;
  test::fill(scene.known, -10.0, -10.0, 10.0, -1.1);
  test::fill(scene.known, -10.0, 1.1, 10.0, 10.0);
  scene.robot = {0.0, 0.84};
  scene.people = {{1, {4.0, 0.0}, {-1.3, -0.1}}};
  const AvoidanceChoice held = scene.run();
  expect_reachable(scene, held);
  EXPECT_LT(std::abs(held.point.x()), 0.8) << held.message;
  EXPECT_GT(held.point.y(), 0.6) << held.message;

  scene.config.people_potential_saturation = std::numeric_limits<double>::infinity();
  const AvoidanceChoice uncapped = scene.run();
  EXPECT_LT(uncapped.point.x(), -1.5) << "the test no longer shows the jump: " << uncapped.message;
}

TEST(AvoidanceScene, NoFreeSpaceFallsBackAndSaysSo) {
  // A 0.4 m wide slot along x: no cell is far enough from the walls for the Go1 (0.229 m from
  // their cell centres), and the way out of the people's way can only run along it.
  Scene scene;
  scene.known = test::open_map(-10.0, -10.0, 10.0, 10.0, 0.05);
  test::fill(scene.known, -10.0, -10.0, 10.0, 10.0);
  test::fill(scene.known, -5.0, -0.2, 5.0, 0.2, OccupancyGrid::kFree);
  scene.people = {{1, {2.0, 0.0}, {-1.0, 0.0}}};
  scene.came_from = {{-3.0, 0.0}, {-1.0, 0.0}, {-0.5, 0.0}};
  const AvoidanceChoice back = scene.run();
  EXPECT_EQ(back.outcome, AvoidanceOutcome::kFallbackRetreatAlongPath);
  EXPECT_TRUE(back.candidates.empty());
  EXPECT_EQ(back.best, -1);
  EXPECT_NEAR(back.point.x(), -1.0, 1e-9);  // 1 m back along the way it came
  EXPECT_NE(back.message.find("no feasible avoidance point"), std::string::npos) << back.message;
  EXPECT_NE(back.message.find("along the way the robot came"), std::string::npos) << back.message;

  // Someone catching up from behind: the way back leads toward them, so it steps out of their
  // way, which in the slot is ahead.
  scene.people = {{1, {-2.0, 0.0}, {1.3, 0.0}}};
  const AvoidanceChoice ahead = scene.run();
  EXPECT_EQ(ahead.outcome, AvoidanceOutcome::kFallbackAwayFromPeople) << ahead.message;
  EXPECT_NEAR(ahead.point.x(), 1.0, 1e-9);
  EXPECT_NE(ahead.message.find("leads into someone's path"), std::string::npos) << ahead.message;
  // Toward them but beside their path (by a corridor's wall), the way back is still taken.
  scene.people = {{1, {-2.0, 0.8}, {1.3, 0.0}}};
  EXPECT_EQ(scene.run().outcome, AvoidanceOutcome::kFallbackRetreatAlongPath);
  // So is the way back of a robot that backed away from someone walking toward its face: it
  // faces them (as the robot in a corridor walking on toward its goal after backing up).
  scene.people = {{1, {-2.0, 0.0}, {1.3, 0.0}}};
  scene.robot_yaw = M_PI;
  EXPECT_EQ(scene.run().outcome, AvoidanceOutcome::kFallbackRetreatAlongPath);
  scene.robot_yaw = kNaN;  // no heading: nobody counts as catching up
  EXPECT_EQ(scene.run().outcome, AvoidanceOutcome::kFallbackRetreatAlongPath);
  scene.robot_yaw = 0.0;
  // And one who has passed and walks away does not count.
  scene.people = {{1, {2.0, 0.0}, {-1.0, 0.0}}, {2, {-0.7, 0.3}, {-1.3, 0.0}}};
  const AvoidanceChoice passed = scene.run();
  EXPECT_EQ(passed.outcome, AvoidanceOutcome::kFallbackRetreatAlongPath) << passed.message;
  EXPECT_NEAR(passed.point.x(), -1.0, 1e-9);

  scene.people = {{1, {2.0, 0.0}, {-1.0, 0.0}}};
  scene.came_from.clear();
  const AvoidanceChoice away = scene.run();
  EXPECT_EQ(away.outcome, AvoidanceOutcome::kFallbackAwayFromPeople);
  EXPECT_NEAR(away.point.x(), -1.0, 1e-9);
  EXPECT_NE(away.message.find("out of the people's way"), std::string::npos) << away.message;

  scene.people.clear();
  const AvoidanceChoice stay = scene.run();
  EXPECT_EQ(stay.outcome, AvoidanceOutcome::kFallbackStay);
  EXPECT_EQ(stay.point, scene.robot);
  EXPECT_STRNE(to_string(stay.outcome), "unknown");
}

TEST(AvoidanceScene, ByTheWallWithNothingFeasibleTheWayBackDoesNotLeadIntoTheOncomingLane) {
  // The robot stands by the wall of the 2.2 m corridor, where it stepped from the centre line;
  // three people come along the corridor, the last of them drifting toward the robot's wall,
  // and leave nothing feasible. The way it came is its side step, back to the centre line in
  // front of them (corridor_multi, truth perception, bench seed 19): not taken; the robot steps
  // out of their way along the wall instead.
  Scene scene;
  test::fill(scene.known, -10.0, -10.0, 10.0, -1.1);
  test::fill(scene.known, -10.0, 1.1, 10.0, 10.0);
  scene.robot = {0.0, -0.89};
  scene.came_from = {{-0.5, 0.0}, {0.0, 0.0}, {0.0, -0.45}};
  scene.people = {{1, {1.7, 0.2}, {-1.2, 0.15}}, {2, {3.0, 0.0}, {-1.1, 0.0}}, {3, {5.0, -0.1}, {-1.4, -0.08}}};
  const AvoidanceChoice choice = scene.run();
  ASSERT_NE(choice.outcome, AvoidanceOutcome::kSelected) << "the scene no longer leaves nothing feasible: " << choice.message;
  EXPECT_EQ(choice.outcome, AvoidanceOutcome::kFallbackAwayFromPeople) << choice.message;
  EXPECT_LT(choice.point.y(), -0.75) << choice.message;  // still by the wall
  EXPECT_NE(choice.message.find("leads into someone's path"), std::string::npos) << choice.message;
  // Nor is half of that side step, which ends in their lane without crossing anyone's line.
  scene.came_from = {{0.0, -0.45}};
  EXPECT_EQ(scene.run().outcome, AvoidanceOutcome::kFallbackAwayFromPeople);
  // Along the wall the way back is taken, either way: toward the people, and away from them
  // although the last one's line comes 0.06 m nearer there (fallback_lane_tolerance).
  for (const double ahead : {1.0, -1.0}) {
    scene.came_from = {{-ahead, -0.89}, {ahead, -0.89}};
    const AvoidanceChoice along = scene.run();
    EXPECT_EQ(along.outcome, AvoidanceOutcome::kFallbackRetreatAlongPath) << along.message;
    EXPECT_NEAR(along.point.x(), ahead, 1e-9);
  }
  // A way back across someone's line is not taken, though it ends no nearer to it than the robot
  // stands (0.5 m on the other side).
  scene.people = {{1, {4.0, -0.3}, {-1.3, 0.0}}};
  scene.robot = {0.0, -0.8};
  scene.came_from = {{0.0, 0.4}};
  const AvoidanceChoice across = scene.run();
  ASSERT_NE(across.outcome, AvoidanceOutcome::kSelected) << across.message;
  EXPECT_NE(across.outcome, AvoidanceOutcome::kFallbackRetreatAlongPath) << across.message;
}

TEST(AvoidanceScene, WhileTheGoalHoldsItsSideXStarStaysThere) {
  // A person walking at the robot along y = 0, 8 m away; the encounter's side step was to the
  // robot's right (y < 0), where a wall with a shallow recess leaves too little room for a side
  // step, so the goal rule holds that side (side_switch_cycles). The recess still has a few
  // feasible cells; x* stays in them instead of crossing the person's path to the open left.
  Scene scene;
  test::fill(scene.known, -10.0, -10.0, -0.5, -0.1);
  test::fill(scene.known, 0.5, -10.0, 10.0, -0.1);
  test::fill(scene.known, -0.5, -10.0, 0.5, -0.8);
  scene.robot = {0.0, 0.3};
  scene.people = {{1, {8.0, 0.0}, {-1.3, 0.0}}};
  scene.costmap.update(scene.robot, &scene.known, {}, scene.people);
  const AvoidanceGoal previous_goal{{0.0, -1.2}, GoalRule::kBeside};
  scene.field.compute(scene.costmap, scene.people, previous_goal);
  ASSERT_LT(scene.field.goal().position.y(), 0.0) << "the goal rule no longer holds the side";
  ASSERT_GT(scene.field.goal().held_cycles, 0);
  ASSERT_TRUE(scene.field.goal().held_side.has_value());
  AvoidanceRequest request;
  request.robot = scene.robot;
  request.people = scene.people;
  request.previous_point = Eigen::Vector2d(0.0, -0.3);
  ASSERT_TRUE(scene.field.feasible(*request.previous_point) &&
              scene.field.path_feasible(scene.robot, *request.previous_point));
  const AvoidancePointSelector selector(scene.config);
  const AvoidanceChoice held = selector.select(scene.costmap, scene.field, request);
  EXPECT_EQ(held.outcome, AvoidanceOutcome::kSelected) << held.message;
  EXPECT_LT(held.point.y(), 0.0) << held.message;
  // Few samples, none in the recess: the previous x*, still feasible there, is the one
  // candidate on the goal's side. Without the goal's pull (w_pot 0) and the hysteresis, staying
  // across scores better; the previous x* is taken all the same.
  AvoidancePointConfig few = scene.config;
  few.samples = 20;
  few.w_pot = 0.0;
  few.w_hyst = 0.0;
  const AvoidanceChoice kept = AvoidancePointSelector(few).select(scene.costmap, scene.field, request);
  const auto in_recess = [](const AvoidanceCandidate& c) { return c.position.y() < 0.0; };
  ASSERT_EQ(std::count_if(kept.candidates.begin(), kept.candidates.end(), in_recess), 1);
  EXPECT_EQ(kept.outcome, AvoidanceOutcome::kSelected) << kept.message;
  EXPECT_EQ(kept.point, *request.previous_point);
  EXPECT_TRUE(std::any_of(kept.candidates.begin(), kept.candidates.end(),
                          [&](const AvoidanceCandidate& c) { return c.score > kept.candidates[kept.best].score; }))
      << "the test no longer shows the hold: the kept point is the best anyway";
  // A previous x* that is no longer feasible is not kept: the best candidate is taken, across.
  request.previous_point = Eigen::Vector2d(0.4, -0.3);
  ASSERT_FALSE(scene.field.feasible(*request.previous_point));
  const AvoidanceChoice moved = AvoidancePointSelector(few).select(scene.costmap, scene.field, request);
  EXPECT_EQ(moved.outcome, AvoidanceOutcome::kSelected) << moved.message;
  EXPECT_GT(moved.point.y(), 0.0);
  // Without the hold (a fresh encounter), x* is the best candidate wherever it lies.
  scene.field.compute(scene.costmap, scene.people);
  ASSERT_EQ(scene.field.goal().held_cycles, 0);
  ASSERT_FALSE(scene.field.goal().held_side.has_value());
  request.previous_point.reset();
  const AvoidanceChoice fresh = selector.select(scene.costmap, scene.field, request);
  EXPECT_EQ(fresh.outcome, AvoidanceOutcome::kSelected) << fresh.message;
  EXPECT_GT(fresh.point.y(), 0.0);
}

TEST(AvoidanceScene, APersonWalkingPastOutsideTheSafetyRadiusRaisesNoRisk) {
  // The whole chain from measurements: a person passing 3 m to the side of the idle robot.
  prediction::Predictor predictor;
  prediction::ConflictRisk risk;
  const std::vector<prediction::TrackId> ids = {5};
  const std::vector<StampedPose> robot = {StampedPose{0.0, Pose3::from_pose2(Pose2(0.0, 0.0, 0.0))}};
  for (int k = 0; k <= 90; ++k) {
    const double t = 0.1 * k;
    predictor.update(5, t, Eigen::Vector2d(-6.0 + 1.3 * t, 3.0));
    const prediction::ConflictAssessment a = risk.update(t, predictor, ids, robot);
    ASSERT_EQ(a.status, prediction::ConflictStatus::kEvaluated);
    ASSERT_FALSE(a.risk) << "t=" << t;
  }
  // Its swept footprint never comes near the robot either: staying put is feasible and safe.
  Scene scene;
  scene.people = prediction::predicted_people(predictor, ids, 4.6);  // abreast of the robot
  const AvoidanceChoice choice = scene.run();
  expect_reachable(scene, choice);
  EXPECT_GT(scene.costmap.distance(scene.robot), 2.0);
}

TEST(AvoidanceScene, RrtTreeReachesAroundACornerWhereStraightLinesCannot) {
  // An L-shaped corridor, 1.6 m wide: along x from the robot at (2, 0) westwards, turning north
  // at x in [-0.8, 0.8]. The target is up the northern leg, out of sight of the robot.
  Scene scene;
  test::fill(scene.known, -10.0, -10.0, 10.0, 10.0);
  test::fill(scene.known, -0.8, -0.8, 10.0, 0.8, OccupancyGrid::kFree);
  test::fill(scene.known, -0.8, -0.8, 0.8, 10.0, OccupancyGrid::kFree);
  scene.robot = {2.0, 0.0};
  scene.costmap.update(scene.robot, &scene.known, {}, {});
  scene.field.compute(scene.costmap, Eigen::Vector2d(0.0, 3.0));
  AvoidanceRequest request;
  request.robot = scene.robot;

  const AvoidanceChoice direct = AvoidancePointSelector(scene.config).select(scene.costmap, scene.field, request);
  ASSERT_EQ(direct.outcome, AvoidanceOutcome::kSelected);
  EXPECT_LT(direct.point.y(), 1.0) << "a straight line cannot turn the corner";

  AvoidancePointConfig tree_config;
  tree_config.rrt_tree = true;
  scene.config = tree_config;
  const AvoidanceChoice tree = AvoidancePointSelector(tree_config).select(scene.costmap, scene.field, request);
  expect_reachable(scene, tree);
  EXPECT_GT(tree.point.y(), 1.5) << tree.message;
  EXPECT_LT(std::abs(tree.point.x()), 0.8 - 0.2) << "up the northern leg, clear of its walls";
  EXPECT_GE(tree.path.size(), 3u) << "the branch bends";
  EXPECT_GT(tree.candidates[tree.best].distance, (tree.point - scene.robot).norm() + 0.1);
}

TEST(AvoidancePointSelector, HysteresisKeepsThePreviousChoiceWhenTwoSidesAreEqual) {
  // A standing person straight ahead and a wall behind: left and right are mirror images.
  Scene scene;
  test::fill(scene.known, -10.0, -10.0, -0.8, 10.0);
  scene.people = {{1, {1.0, 0.0}, {0.0, 0.0}}};
  scene.costmap.update(scene.robot, &scene.known, {}, scene.people);
  scene.field.compute(scene.costmap, scene.robot);
  AvoidanceRequest request;
  request.robot = scene.robot;
  request.people = scene.people;
  for (const double side : {1.0, -1.0}) {
    request.previous_point = Eigen::Vector2d(-0.5, side * 1.2);
    const AvoidanceChoice choice = AvoidancePointSelector().select(scene.costmap, scene.field, request);
    ASSERT_EQ(choice.outcome, AvoidanceOutcome::kSelected);
    EXPECT_GT(side * choice.point.y(), 0.3) << "side " << side << ": " << choice.message;
  }
  // Without the hysteresis term the previous point makes no difference.
  AvoidancePointConfig no_hysteresis;
  no_hysteresis.w_hyst = 0.0;
  request.previous_point = Eigen::Vector2d(-0.5, 1.2);
  const Eigen::Vector2d a = AvoidancePointSelector(no_hysteresis).select(scene.costmap, scene.field, request).point;
  request.previous_point = Eigen::Vector2d(-0.5, -1.2);
  const Eigen::Vector2d b = AvoidancePointSelector(no_hysteresis).select(scene.costmap, scene.field, request).point;
  EXPECT_EQ(a, b);
}

TEST(AvoidancePointSelector, IsDeterministicAndHandlesABadRobotPosition) {
  Scene scene;
  scene.people = {{1, {5.0, 0.0}, {-1.3, 0.0}}};
  const AvoidanceChoice a = scene.run();
  const AvoidanceChoice b = scene.run();
  ASSERT_EQ(a.candidates.size(), b.candidates.size());
  EXPECT_EQ(a.point, b.point);

  AvoidanceRequest request;
  request.robot = {kNaN, 0.0};
  const AvoidanceChoice bad = AvoidancePointSelector().select(scene.costmap, scene.field, request);
  EXPECT_EQ(bad.outcome, AvoidanceOutcome::kFallbackStay);
  EXPECT_NE(bad.message.find("not finite"), std::string::npos);
}

TEST(AvoidancePointSelector, RejectsAConfigThatCannotWork) {
  AvoidancePointConfig config;
  config.samples = -1;
  EXPECT_THROW(AvoidancePointSelector{config}, std::invalid_argument);
  config = {};
  config.rrt_step = 0.0;
  EXPECT_THROW(AvoidancePointSelector{config}, std::invalid_argument);
  config = {};
  config.w_pot = kNaN;
  EXPECT_THROW(AvoidancePointSelector{config}, std::invalid_argument);
  config = {};
  config.fallback_lane = -0.1;
  EXPECT_THROW(AvoidancePointSelector{config}, std::invalid_argument);
}

}  // namespace
}  // namespace stepaside::planning
