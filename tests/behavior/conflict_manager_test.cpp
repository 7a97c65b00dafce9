#include "behavior/conflict_manager.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace stepaside::behavior {
namespace {

BehaviorInput at(Time t, const Pose2& robot, bool risk = false, std::optional<Pose2> point = std::nullopt,
                 std::optional<double> ttc = std::nullopt) {
  return {t, robot, risk, ttc, point, std::nullopt};
}

int count_entries(const ConflictManager& m, State s) {
  int n = 0;
  for (const Transition& tr : m.transitions()) n += tr.to == s;
  return n;
}

TEST(ConflictManager, StandingRobotYieldsThenReturnsToTheRememberedPose) {
  ConflictManager m;
  const Pose2 home(1.0, 2.0, 0.5);
  m.set_task(Task::stay(home), 0.0);
  EXPECT_EQ(m.update(at(0.1, home)).state, State::kIdle);
  EXPECT_EQ(m.update(at(0.1, home)).target->t, home.t);

  const Pose2 aside(1.0, 3.0, 0.5);
  BehaviorDecision d = m.update(at(0.2, home, true, aside, 2.4));
  EXPECT_EQ(d.state, State::kAvoiding);
  ASSERT_TRUE(d.target);
  EXPECT_EQ(d.target->t, aside.t);
  EXPECT_EQ(m.transitions().back().reason, "conflict predicted in 2.4 s");
  EXPECT_DOUBLE_EQ(*m.transitions().back().time_to_conflict, 2.4);

  // The person passes; the risk clears: back home.
  d = m.update(at(2.0, aside, false));
  EXPECT_EQ(d.state, State::kResuming);
  EXPECT_EQ(d.target->t, home.t);
  EXPECT_DOUBLE_EQ(d.target->yaw, home.yaw);
  EXPECT_EQ(m.update(at(2.5, Pose2(1.0, 2.5, 0.5))).state, State::kResuming);  // not there yet
  EXPECT_EQ(m.update(at(3.0, Pose2(1.02, 2.03, 0.5 + 0.05))).state, State::kIdle);
  EXPECT_EQ(m.completed_cycles(), 1);
  EXPECT_EQ(m.transitions().back().reason, "remembered pose regained");
}

TEST(ConflictManager, HomeNeedsTheHeadingToo) {
  ConflictManagerConfig config;
  ConflictManager m(config);
  const Pose2 home(0.0, 0.0, 0.0);
  m.set_task(Task::stay(home), 0.0);
  m.update(at(0.1, home, true, Pose2(0, 1, 0)));
  m.update(at(2.0, Pose2(0, 1, 0)));
  ASSERT_EQ(m.state(), State::kResuming);
  // 10 degrees off: over the 5 degree tolerance.
  EXPECT_EQ(m.update(at(3.0, Pose2(0.0, 0.0, 10.0 * M_PI / 180.0))).state, State::kResuming);
  EXPECT_EQ(m.update(at(3.1, Pose2(0.0, 0.0, 4.0 * M_PI / 180.0))).state, State::kIdle);
}

TEST(ConflictManager, NavigatingRobotYieldsThenGoesOnToTheGoal) {
  ConflictManager m;
  const Pose2 goal(20.0, 0.0, 0.0);
  m.set_task(Task::go_to(goal), 0.0);
  EXPECT_EQ(m.update(at(0.1, Pose2(0, 0, 0))).state, State::kNavigating);
  EXPECT_EQ(m.update(at(0.1, Pose2(0, 0, 0))).target->t, goal.t);
  EXPECT_TRUE(m.update(at(0.1, Pose2(0, 0, 0))).navigating);

  // At x = 5 a person comes; the robot steps to the side of the corridor.
  EXPECT_EQ(m.update(at(5.0, Pose2(5, 0, 0), true, Pose2(5, 0.8, 0))).state, State::kAvoiding);
  EXPECT_EQ(m.update(at(7.0, Pose2(5, 0.8, 0))).state, State::kResuming);
  EXPECT_EQ(m.update(at(7.0, Pose2(5, 0.8, 0))).target->t, goal.t);
  // Back within 0.3 m of the line it was on: navigating again, the same goal.
  EXPECT_EQ(m.update(at(8.0, Pose2(6, 0.2, 0))).state, State::kNavigating);
  EXPECT_EQ(m.completed_cycles(), 1);
  EXPECT_EQ(m.update(at(20.0, Pose2(19.9, 0.05, 0))).state, State::kIdle);
  EXPECT_EQ(m.task().kind, Task::Kind::kStay);
  EXPECT_EQ(m.task().goal.t, goal.t);
  EXPECT_EQ(m.transitions().back().reason, "goal reached; holding it");
}

TEST(ConflictManager, ResumingOnADetourLaneEndsOnTheLane) {
  ConflictManager m;
  m.set_task(Task::go_to(Pose2(20.0, 0.0, 0.0)), 0.0);
  m.update(at(0.1, Pose2(0, 0, 0)));
  m.update(at(5.0, Pose2(5, 0, 0), true, Pose2(5, 0.8, 0)));
  ASSERT_EQ(m.update(at(7.0, Pose2(5, 0.8, 0))).state, State::kResuming);
  // The pipeline resumes on a lane 2 m to the left: crossing the interrupted course on the way
  // there is not the end of the cycle, reaching the lane is.
  BehaviorInput crossing = at(7.5, Pose2(5.5, 0.1, 0));
  crossing.lane = std::pair(Eigen::Vector2d(7, 2), Eigen::Vector2d(16, 2));
  EXPECT_EQ(m.update(crossing).state, State::kResuming);
  BehaviorInput on_lane = at(9.0, Pose2(7.5, 1.8, 0));
  on_lane.lane = crossing.lane;
  EXPECT_EQ(m.update(on_lane).state, State::kNavigating);
  EXPECT_EQ(m.transitions().back().reason, "on the detour lane");
  EXPECT_EQ(m.completed_cycles(), 1);
}

TEST(ConflictManager, ARiskThatFlickersOffDoesNotEndTheAvoidance) {
  ConflictManager m;  // min_avoid_time 1 s
  m.set_task(Task::stay(Pose2()), 0.0);
  m.update(at(0.0, Pose2(), true, Pose2(0, 1, 0)));
  EXPECT_EQ(m.update(at(0.3, Pose2(0, 0.3, 0), false)).state, State::kAvoiding);
  EXPECT_EQ(m.update(at(0.4, Pose2(0, 0.4, 0), true)).state, State::kAvoiding);
  EXPECT_EQ(m.update(at(0.5, Pose2(0, 0.5, 0), false)).state, State::kAvoiding);
  EXPECT_EQ(m.update(at(1.1, Pose2(0, 0.9, 0), false)).state, State::kResuming);
  EXPECT_EQ(count_entries(m, State::kAvoiding), 1);
}

TEST(ConflictManager, OneEncounterGivesOneCycleOverAScriptedRun) {
  // A 10 Hz script: risk from 2 s to 5 s (as ConflictRisk would give it, already hysteretic);
  // the robot moves 0.1 m per cycle toward its current target.
  ConflictManager m;
  const Pose2 home(0, 0, 0);
  m.set_task(Task::stay(home), 0.0);
  Pose2 robot = home;
  for (int k = 0; k <= 120; ++k) {
    const Time t = 0.1 * k;
    const bool risk = t >= 2.0 && t < 5.0;
    const BehaviorDecision d = m.update(at(t, robot, risk, Pose2(0, 1.0, 0), 3.0 - (t - 2.0)));
    if (d.target) {
      const Eigen::Vector2d step = d.target->t - robot.t;
      robot.t += step.norm() > 0.1 ? (0.1 * step.normalized()).eval() : step;
    }
  }
  EXPECT_EQ(m.state(), State::kIdle);
  EXPECT_EQ(count_entries(m, State::kAvoiding), 1);
  EXPECT_EQ(count_entries(m, State::kResuming), 1);
  EXPECT_EQ(m.completed_cycles(), 1);
  EXPECT_NEAR(robot.t.norm(), 0.0, 1e-9);
}

TEST(ConflictManager, ARiskWhileResumingYieldsAgain) {
  ConflictManager m;
  m.set_task(Task::stay(Pose2()), 0.0);
  m.update(at(0.0, Pose2(), true, Pose2(0, 1, 0)));
  m.update(at(1.5, Pose2(0, 1, 0)));
  ASSERT_EQ(m.state(), State::kResuming);
  const BehaviorDecision d = m.update(at(1.6, Pose2(0, 0.9, 0), true, Pose2(0, -1, 0), 1.2));
  EXPECT_EQ(d.state, State::kAvoiding);
  EXPECT_EQ(d.target->t, Eigen::Vector2d(0, -1));
  EXPECT_EQ(m.transitions().back().reason, "conflict predicted again while resuming in 1.2 s");
  EXPECT_EQ(m.completed_cycles(), 0);
}

TEST(ConflictManager, AvoidingWithoutAPointYetHoldsStill) {
  ConflictManager m;
  m.set_task(Task::go_to(Pose2(5, 0, 0)), 0.0);
  const BehaviorDecision d = m.update(at(0.1, Pose2(), true));
  EXPECT_EQ(d.state, State::kAvoiding);
  EXPECT_FALSE(d.target);
  // The selector's point arrives next cycle and is kept when a later cycle has none.
  m.update(at(0.2, Pose2(), true, Pose2(0, 1, 0)));
  EXPECT_EQ(m.update(at(0.3, Pose2(), true)).target->t, Eigen::Vector2d(0, 1));
}

TEST(ConflictManager, RejectsBadConfig) {
  ConflictManagerConfig config;
  config.min_avoid_time = -1.0;
  EXPECT_THROW(ConflictManager{config}, std::invalid_argument);
  config = {};
  config.goal_tolerance = std::nan("");
  EXPECT_THROW(ConflictManager{config}, std::invalid_argument);
}

}  // namespace
}  // namespace stepaside::behavior
