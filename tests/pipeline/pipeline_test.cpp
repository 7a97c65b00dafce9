#include "pipeline/pipeline.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace stepaside::pipeline {
namespace {

PointFrame empty_frame(Time t) {
  PointFrame f;
  f.stamp = t;
  return f;
}

OdometrySample at_rest(Time t, const Pose2& pose = {}) { return {t, Pose3::from_pose2(pose), {}}; }

// One cycle at time t of a robot held at the origin, with one person seen at `at`.
Command step_with_person(Pipeline& p, Time t, const Eigen::Vector2d& at) {
  p.push_odometry(at_rest(t));
  p.push_points(empty_frame(t));
  const ObservedPerson person{1, at};
  p.push_people(t, std::span(&person, 1));
  return p.step(t);
}

// One control period at t of a robot whose pose is integrated from its own commands (executed
// exactly): its pose and last command as odometry, no LiDAR, the people seen; then 0.1 s of
// the new command, which is returned. The pipeline's diagnostics are this period's.
Command drive_period(Pipeline& p, Time t, std::span<const ObservedPerson> seen, Pose2& robot, Command& velocity) {
  p.push_odometry({t, Pose3::from_pose2(robot), velocity});
  p.push_points(empty_frame(t));
  p.push_people(t, seen);
  const Command c = p.step(t);
  robot.t += 0.1 * (Eigen::Rotation2Dd(robot.yaw) * Eigen::Vector2d(c.vx, c.vy));
  robot.yaw += 0.1 * c.wz;
  velocity = c;
  return c;
}

TEST(Pipeline, StopsWithoutAPoseOrWithAStaleSensorAndSaysWhy) {
  Pipeline p;
  p.set_task(Task::go_to(Pose2(3.0, 0.0, 0.0)), 0.0);
  Command c = p.step(0.1);
  EXPECT_EQ(c.vx, 0.0);
  EXPECT_EQ(p.diagnostics().stop_reason, "no odometry data yet: stopped");

  // Fresh odometry and LiDAR: it stands for the warm-up from its first pose (truth perception
  // as well as full), then drives toward the goal.
  const double warm_up = p.config().perception_warm_up;
  int k = 1;
  for (; 0.1 * k < 0.1 + warm_up + 0.25; ++k) {
    const Time t = 0.1 * k;
    p.push_odometry(at_rest(t));
    p.push_points(empty_frame(t));
    c = p.step(t);
    if (t < 0.1 + warm_up - 0.05) {
      EXPECT_EQ(c.vx, 0.0) << "at " << t;
      EXPECT_NE(p.diagnostics().stop_reason.find("perception warming up"), std::string::npos) << "at " << t;
    }
  }
  EXPECT_TRUE(p.diagnostics().stop_reason.empty());
  EXPECT_GT(c.vx, 0.0);

  // The LiDAR goes silent: stopped within the timeout, and the reason names it.
  for (const int last = k + 5; k < last; ++k) {
    p.push_odometry(at_rest(0.1 * k));
    c = p.step(0.1 * k);
  }
  EXPECT_EQ(c.vx, 0.0);
  EXPECT_EQ(c.vy, 0.0);
  EXPECT_EQ(c.wz, 0.0);
  EXPECT_NE(p.diagnostics().stop_reason.find("lidar stale"), std::string::npos) << p.diagnostics().stop_reason;
}

TEST(Pipeline, IgnoresOdometryThatIsNotFiniteOrGoesBackwards) {
  Pipeline p;
  p.set_task(Task::stay(Pose2()), 0.0);
  p.push_odometry(at_rest(1.0, Pose2(1.0, 0.0, 0.0)));
  p.push_odometry(at_rest(0.5, Pose2(5.0, 0.0, 0.0)));  // backwards: dropped
  OdometrySample bad = at_rest(1.1);
  bad.T_map_base.t.x() = std::nan("");
  p.push_odometry(bad);
  p.push_points(empty_frame(1.1));
  p.step(1.1);
  EXPECT_DOUBLE_EQ(p.diagnostics().robot.x(), 1.0);
}

TEST(Pipeline, ProactiveStandingRobotStepsAsideFromAPersonComingHeadOn) {
  // A person walks at 1.3 m/s straight at a robot holding its pose at the origin.
  Pipeline p;
  p.set_task(Task::stay(Pose2()), 0.0);
  bool avoided = false;
  Eigen::Vector2d target = Eigen::Vector2d::Zero();
  for (int k = 1; k <= 30; ++k) {
    const Time t = 0.1 * k;
    step_with_person(p, t, Eigen::Vector2d(6.0 - 1.3 * t, 0.0));
    if (p.diagnostics().state == behavior::State::kAvoiding && p.diagnostics().target) {
      avoided = true;
      target = p.diagnostics().target->t;
      break;
    }
  }
  ASSERT_TRUE(avoided);
  EXPECT_TRUE(p.diagnostics().risk);
  ASSERT_TRUE(p.diagnostics().avoidance);
  // x_g is the side step of the goal rule, and the diagnostics say so (the report shows it).
  EXPECT_EQ(p.diagnostics().field_goal.rule, planning::GoalRule::kBeside)
      << planning::to_string(p.diagnostics().field_goal.rule);
  ASSERT_TRUE(p.diagnostics().time_to_conflict);
  EXPECT_GT(*p.diagnostics().time_to_conflict, 1.5);  // the reaction margin
  // Out of the person's path (y = 0) by more than the safety radius, or well back from them.
  EXPECT_TRUE(std::abs(target.y()) > 1.0 || target.x() < -1.0) << target.transpose();
}

TEST(Pipeline, ConventionalNeverYields) {
  PipelineConfig config;
  config.strategy = "conventional";
  Pipeline p(config);
  p.set_task(Task::stay(Pose2()), 0.0);
  for (int k = 1; k <= 30; ++k) {
    const Time t = 0.1 * k;
    step_with_person(p, t, Eigen::Vector2d(6.0 - 1.3 * t, 0.0));
    EXPECT_NE(p.diagnostics().state, behavior::State::kAvoiding);
  }
}

// The conventional baseline is teb_local_planner's: with no feasible band it brakes, even with
// the TEB's escape configured (the proactive strategy's). A person walks head-on through a
// robot that is to drive 3 m ahead; the robot's odometry holds it at the origin.
TEST(Pipeline, ConventionalBrakesWhenNoBandIsFeasibleItDoesNotEscape) {
  for (const char* strategy : {"conventional", "proactive"}) {
    PipelineConfig config;
    config.strategy = strategy;
    ASSERT_GT(config.teb.escape_horizon, 0.0);
    Pipeline p(config);
    p.set_task(Task::go_to(Pose2(3.0, 0.0, 0.0)), 0.0);
    int infeasible = 0, escaping = 0;
    for (int k = 1; k <= 50; ++k) {
      const Time t = 0.1 * k;
      step_with_person(p, t, Eigen::Vector2d(4.0 - 1.3 * t, 0.05));
      infeasible += p.diagnostics().planner_status == "no feasible band";
      escaping += p.diagnostics().planner_status == "escaping";
    }
    if (std::string(strategy) == "conventional") {
      EXPECT_GT(infeasible, 0);
      EXPECT_EQ(escaping, 0);
    } else {
      EXPECT_GT(escaping, 0);
    }
  }
}

// A robot walking to a goal 24 m ahead catches up with a person walking the same way at half
// its speed. Resuming along the interrupted course, it could only follow them (every time the
// gap opens it resumes and meets them again); a detour beside them is clear, so it overtakes.
// The robot's pose is integrated from its own commands; the person's path is scripted.
struct Overtaking {
  double time_to_goal = -1.0;  ///< s, -1: not reached in 60 s
  double min_distance = 1e9;   ///< m, robot to person centres
  int cycles = 0;              ///< avoidance episodes (entries into AVOIDING)
  bool detoured = false;
};

Overtaking overtake_slow_walker(const PipelineConfig& config) {
  Pipeline p(config);
  p.set_task(Task::go_to(Pose2(24.0, 0.0, 0.0)), 0.0);
  Pose2 robot;
  Command velocity;  // the last command, executed exactly
  Overtaking out;
  for (int k = 1; k <= 600; ++k) {
    const Time t = 0.1 * k;
    const ObservedPerson seen{1, Eigen::Vector2d(4.0 + 0.4 * t, 0.0)};
    out.min_distance = std::min(out.min_distance, (robot.t - seen.position).norm());
    if ((robot.t - Eigen::Vector2d(24.0, 0.0)).norm() < 0.25) {
      out.time_to_goal = t;
      break;
    }
    drive_period(p, t, std::span(&seen, 1), robot, velocity);
    out.detoured = out.detoured || p.diagnostics().detour.has_value();
  }
  for (const behavior::Transition& tr : p.behavior().transitions())
    out.cycles += tr.to == behavior::State::kAvoiding;
  return out;
}

TEST(Pipeline, ProactiveOvertakesASlowWalkerOnADetourInsteadOfFollowingThem) {
  const Overtaking with = overtake_slow_walker({});
  EXPECT_TRUE(with.detoured);
  // Behind the person all the way, the robot would arrive after them (at 50 s); on its own it
  // needs 32 s (2 s of warm-up, 24 m at 0.8 m/s).
  EXPECT_GT(with.time_to_goal, 0.0);
  EXPECT_LT(with.time_to_goal, 40.0);
  EXPECT_GT(with.min_distance, 1.0);
  EXPECT_LE(with.cycles, 2);

  PipelineConfig paper;  // resume along the interrupted course only
  paper.resume.detour_offsets.clear();
  const Overtaking without = overtake_slow_walker(paper);
  EXPECT_FALSE(without.detoured);
  EXPECT_TRUE(without.time_to_goal < 0.0 || without.time_to_goal > with.time_to_goal + 5.0)
      << without.time_to_goal << " s against " << with.time_to_goal << " s";
  EXPECT_GT(without.cycles, with.cycles);
}

// The doorway scenario: a wall across the room at x = 0 with a 1 m door; the robot walks from
// (-4.5, 0) to (4.5, 0) and a person comes through the door the other way, then turns off
// toward the side the robot stepped aside to. While the robot yields, the course the conflict
// test judges for resuming is the one it would walk, through the door: kept from before the
// avoidance, it ran straight from the robot through the wall, and in the doorway scenario (full
// perception, bench seed 5) the robot resumed toward the person on the real path and yielded
// again. The robot's pose is integrated from its own commands; the person's path is scripted.
TEST(Pipeline, WhileYieldingTheCourseJudgedForResumingIsOneTheRobotCanWalk) {
  OccupancyGrid map(320, 240, 0.05, {-8.0, -6.0});
  for (int r = 0; r < map.height; ++r)
    for (int c = 0; c < map.width; ++c) {
      const Eigen::Vector2d x = map.center_of(c, r);
      if (std::abs(x.x()) < 0.1 && std::abs(x.y()) > 0.5) map.at(c, r) = OccupancyGrid::kOccupied;
    }
  const auto crosses_wall = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const int n = static_cast<int>(std::ceil((b - a).norm() / 0.02));
    for (int i = 0; i <= n; ++i) {
      const std::optional<Eigen::Vector2i> cell = map.cell_of(a + (n ? double(i) / n : 0.0) * (b - a));
      if (cell && map.occupied(cell->x(), cell->y())) return true;
    }
    return false;
  };
  const PipelineConfig config;
  Pipeline p(config, &map);
  const Eigen::Vector2d goal(4.5, 0.0);
  p.set_task(Task::go_to(Pose2(goal, 0.0)), 0.0);
  Pose2 robot(-3.0, 0.0, 0.0);
  Command velocity;
  const std::vector<Eigen::Vector2d> walk = {{5.0, 0.4}, {1.0, 0.0}, {-1.0, 0.0}, {-5.0, 2.5}};
  const auto person_at = [&](Time t) {
    double s = std::max(0.0, 1.2 * (t - 3.5));
    for (std::size_t i = 1; i < walk.size(); ++i) {
      const double length = (walk[i] - walk[i - 1]).norm();
      if (s <= length) return Eigen::Vector2d(walk[i - 1] + s / length * (walk[i] - walk[i - 1]));
      s -= length;
    }
    return walk.back();
  };
  double reached = -1.0;
  Time avoiding_since = -1.0;  // s, -1: not avoiding
  int judged = 0, through_wall = 0;
  for (int k = 1; k <= 270 && reached < 0.0; ++k) {
    const Time t = 0.1 * k;
    const ObservedPerson seen{1, person_at(t)};
    if ((robot.t - goal).norm() < 0.25) reached = t;
    drive_period(p, t, std::span(&seen, 1), robot, velocity);
    const CycleDiagnostics& d = p.diagnostics();
    if (d.state != behavior::State::kAvoiding) avoiding_since = -1.0;
    else if (avoiding_since < 0.0) avoiding_since = t;
    // Once the global path has been replanned since the avoidance began (the future is laid
    // out before this cycle's replanning).
    if (avoiding_since >= 0.0 && t - avoiding_since > config.replan_period + 0.15) {
      ++judged;
      for (std::size_t i = 1; i < d.robot_future.size(); ++i)
        if (crosses_wall(d.robot_future[i - 1].pose.t.head<2>(), d.robot_future[i].pose.t.head<2>())) {
          ++through_wall;
          break;
        }
    }
  }
  EXPECT_GT(judged, 10) << "the robot no longer yields long enough for the test";
  EXPECT_EQ(through_wall, 0) << "of " << judged << " cycles";
  int cycles = 0;
  for (const behavior::Transition& tr : p.behavior().transitions()) cycles += tr.to == behavior::State::kAvoiding;
  EXPECT_EQ(cycles, 1);
  EXPECT_GT(reached, 0.0) << "the goal was not reached in 27 s";
}

// The paper's corridor (2.2 m wide, walls beyond |y| = 1.1 m): the robot walks from (0, 0)
// to (16, 0) and a person who does not yield walks the centre line the other way, so the robot
// steps aside to a wall and lets them pass. Once it resumes, it sets off toward its goal. With
// the global path kept from while it yielded (planned from where it stood up to replan_period
// earlier), the path joined the centre line behind it, and it walked back and sideways first
// (non_yielding, bench seed 15: 1.5 s for 0.4 m of progress). The robot's pose is integrated from
// its own commands; the person's path is scripted.
TEST(Pipeline, ResumingFromTheWallTheRobotSetsOffTowardItsGoal) {
  OccupancyGrid map(420, 52, 0.05, {-2.0, -1.3});
  for (int r = 0; r < map.height; ++r)
    for (int c = 0; c < map.width; ++c)
      if (std::abs(map.center_of(c, r).y()) > 1.1) map.at(c, r) = OccupancyGrid::kOccupied;
  Pipeline p(PipelineConfig{}, &map);
  p.set_task(Task::go_to(Pose2(16.0, 0.0, 0.0)), 0.0);
  Pose2 robot;
  Command velocity;
  std::optional<Pose2> resumed_at;  // the robot's pose on entering RESUMING
  Time resumed_t = 0.0;
  double least_x_after = std::numeric_limits<double>::infinity(), x_after_2s = 0.0;
  for (int k = 1; k <= 300; ++k) {
    const Time t = 0.1 * k;
    const ObservedPerson seen{1, Eigen::Vector2d(14.0 - 1.3 * t, 0.0)};
    const Pose2 before = robot;
    drive_period(p, t, std::span(&seen, 1), robot, velocity);
    if (!resumed_at && p.diagnostics().state == behavior::State::kResuming) {
      resumed_at = before;
      resumed_t = t;
    }
    if (resumed_at) {
      least_x_after = std::min(least_x_after, robot.x());
      if (t - resumed_t <= 2.0) x_after_2s = robot.x();
    }
  }
  ASSERT_TRUE(resumed_at) << "the robot did not yield and resume";
  EXPECT_GT(std::abs(resumed_at->y()), 0.6) << "it did not step aside to a wall";
  EXPECT_GT(least_x_after, resumed_at->x() - 0.05) << "it walked back after resuming";
  // 2 s from standing: the lagged start and a diagonal back to the centre line (1.17 m measured;
  // 0.31 m with the path kept from while it yielded).
  EXPECT_GT(x_after_2s - resumed_at->x(), 0.8);
}

// As in crowd_replay: the goal lies 1 m from a lane that people walk every 3 s. The robot comes
// to it across the lane's direction, from 4 m away, while the stream passes (the last walker sets
// off at 27 s). The robot's pose is integrated from its own commands; the walkers are scripted.
struct FinalApproach {
  double closest_to_goal = std::numeric_limits<double>::infinity();  ///< m, in the first 20 s
  double closest_to_people = std::numeric_limits<double>::infinity();  ///< m, robot to person centres
  double time_to_goal = -1.0;  ///< s, within 0.25 m; -1: not in 40 s
};

FinalApproach approach_goal_beside_a_lane(const PipelineConfig& config) {
  Pipeline p(config);
  const Eigen::Vector2d goal(0.0, 0.0);
  p.set_task(Task::go_to(Pose2(goal, M_PI / 2)), 0.0);
  Pose2 robot(0.0, -4.0, M_PI / 2);
  Command velocity;
  FinalApproach out;
  for (int k = 1; k <= 400; ++k) {
    const Time t = 0.1 * k;
    std::vector<ObservedPerson> seen;
    for (int i = 0; i < 10; ++i) {  // walker i sets off 8 m up the lane at 3 i s
      const double x = -8.0 + 1.35 * (t - 3.0 * i);
      if (x > -8.0 && x < 8.0) seen.push_back({static_cast<prediction::TrackId>(i + 1), Eigen::Vector2d(x, 1.0)});
    }
    for (const ObservedPerson& person : seen)
      out.closest_to_people = std::min(out.closest_to_people, (robot.t - person.position).norm());
    if (t <= 20.0) out.closest_to_goal = std::min(out.closest_to_goal, (robot.t - goal).norm());
    if (out.time_to_goal < 0.0 && (robot.t - goal).norm() <= 0.25) out.time_to_goal = t;
    drive_period(p, t, seen, robot, velocity);
  }
  return out;
}

TEST(Pipeline, OnTheFinalApproachTheRobotYieldsBesideItsGoal) {
  const FinalApproach with = approach_goal_beside_a_lane({});
  PipelineConfig side_step;  // x_g beside the people's paths all the way
  side_step.final_approach_distance = 0.0;
  const FinalApproach without = approach_goal_beside_a_lane(side_step);
  // Measured: 0.86 m from the goal, 1.85 m from the nearest walker; beside the walkers' paths
  // 1.23 m and 2.23 m. The goal itself is within the safety radius (1.2 m) of the lane.
  EXPECT_LT(with.closest_to_goal, without.closest_to_goal - 0.25);
  EXPECT_GT(with.closest_to_people, 1.2);
  EXPECT_GT(without.closest_to_people, 1.2);
  ASSERT_GT(with.time_to_goal, 0.0) << "the goal was not reached once the lane was empty";
  EXPECT_LE(with.time_to_goal, without.time_to_goal);
}

// As in crowd_replay's contacts: the robot has stepped aside for someone coming head-on, and a
// person who does not react (a recorded one) walks up from behind, from 3 m, along the line
// where it now stands. Returns the least robot-walker centre distance, m. The robot's pose is
// integrated from its own commands; both people's paths are scripted.
double walked_up_from_behind() {
  Pipeline p;
  p.set_task(Task::stay(Pose2()), 0.0);
  Pose2 robot;
  Command velocity;
  std::optional<Eigen::Vector2d> behind_from;  // where the walker from behind starts
  constexpr Time kBehindStart = 4.0;  // s, once the robot has stepped aside
  double closest = std::numeric_limits<double>::infinity();
  for (int k = 1; k <= 120; ++k) {
    const Time t = 0.1 * k;
    std::vector<ObservedPerson> seen{{1, Eigen::Vector2d(8.0 - 1.3 * t, 0.0)}};
    if (t >= kBehindStart) {
      if (!behind_from) behind_from = robot.t - Eigen::Vector2d(3.0, 0.0);
      const Eigen::Vector2d walker = *behind_from + Eigen::Vector2d(1.4 * (t - kBehindStart), 0.0);
      seen.push_back({2, walker});
      closest = std::min(closest, (robot.t - walker).norm());
    }
    drive_period(p, t, seen, robot, velocity);
  }
  return closest;
}

TEST(Pipeline, ProactiveStepsOutOfTheWayOfAPersonWalkingUpFromBehind) {
  // 0.66 m is contact (the robot's 0.36 m and a person's 0.3 m); 1.01 m measured. The crowd's
  // contacts need more than this (late, noisy tracks among many people: docs/planning.md,
  // "Selection").
  EXPECT_GT(walked_up_from_behind(), 0.9);
}

TEST(Pipeline, RejectsAnUnknownStrategy) {
  PipelineConfig config;
  config.strategy = "bold";
  EXPECT_THROW(Pipeline{config}, std::invalid_argument);
}

TEST(Pipeline, RejectsAWarmUpOrFinalApproachThatIsNotAGoodNumber) {
  for (const double bad : {-1.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    for (double PipelineConfig::*field :
         {&PipelineConfig::perception_warm_up, &PipelineConfig::final_approach_distance}) {
      PipelineConfig config;
      config.*field = bad;
      const std::string name =
          field == &PipelineConfig::perception_warm_up ? "perception_warm_up" : "final_approach_distance";
      try {
        Pipeline p{config};
        ADD_FAILURE() << name << " " << bad << " accepted";
      } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
      }
    }
  }
}

}  // namespace
}  // namespace stepaside::pipeline
