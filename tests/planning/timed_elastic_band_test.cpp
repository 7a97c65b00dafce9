#include "planning/timed_elastic_band.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>

#include "planning/global_planner.hpp"
#include "test_maps.hpp"

namespace stepaside::planning {
namespace {

using Eigen::Vector2d;

constexpr double kPeriod = 0.1;  // s, one control cycle (a LiDAR frame)
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Drive {
  std::vector<Pose2> poses;        ///< the robot after each cycle, the start first
  std::vector<Command> commands;   ///< what the planner commanded each cycle
  double time = 0.0;               ///< s until the goal was reached (or the cycles ran out)
  bool reached = false;
  int failures = 0;                ///< cycles that did not return kOk before the goal
  double max_abs_yaw = 0.0;        ///< largest |yaw| on the way, rad
};

// A request; the fields after the goal are optional.
TebRequest request(Time now, const Pose2& start, const Command& velocity, const Pose2& goal,
                   const DistanceField* field = nullptr, std::span<const Vector2d> path = {},
                   std::span<const PredictedPerson> people = {}) {
  TebRequest r;
  r.now = now;
  r.start = start;
  r.velocity = velocity;
  r.goal = goal;
  r.field = field;
  r.path = path;
  r.people = people;
  return r;
}

// People as the planner gets them at time t.
using PeopleAt = std::function<std::vector<PredictedPerson>(Time)>;

// Closed loop: plan, take the band's command, integrate it for one period with a kinematic base
// that does exactly what it is told.
Drive drive(TimedElasticBand& teb, const Pose2& start, const Pose2& goal, const DistanceField* field,
            const std::vector<Vector2d>& path = {}, const PeopleAt& people_at = {}, int max_cycles = 250) {
  Drive run;
  Pose2 pose = start;
  Command velocity;
  run.poses.push_back(pose);
  for (int cycle = 0; cycle < max_cycles; ++cycle) {
    const Time now = cycle * kPeriod;
    const std::vector<PredictedPerson> people = people_at ? people_at(now) : std::vector<PredictedPerson>{};
    const TebResult result = teb.plan(request(now, pose, velocity, goal, field, path, people));
    if (result.status == TebResult::Status::kGoalReached) {
      run.reached = true;
      break;
    }
    if (!result.ok()) ++run.failures;
    velocity = result.command;
    run.commands.push_back(velocity);
    pose.t += pose.rotation() * Vector2d(velocity.vx, velocity.vy) * kPeriod;
    pose.yaw = wrap_angle(pose.yaw + velocity.wz * kPeriod);
    run.poses.push_back(pose);
    run.time += kPeriod;
    run.max_abs_yaw = std::max(run.max_abs_yaw, std::abs(pose.yaw));
  }
  return run;
}

double closest(const Drive& run, const DistanceField& field) {
  double d = std::numeric_limits<double>::infinity();
  for (const Pose2& p : run.poses) d = std::min(d, field.distance(p.t));
  return d;
}

// A person walking at constant velocity, predicted exactly (3 s at 0.1 s, small covariance).
PeopleAt walker(const Vector2d& from, const Vector2d& velocity) {
  return [=](Time now) {
    PredictedPerson person;
    for (int k = 0; k <= 30; ++k) {
      const Time t = now + 0.1 * k;
      person.samples.push_back({t, from + velocity * t, 0.01 * Eigen::Matrix2d::Identity()});
    }
    return std::vector<PredictedPerson>{person};
  };
}

TEST(TimedElasticBand, ReachesAGoalInFreeSpace) {
  // drive()'s base follows each command at once: nothing to lead (TebConfig::command_lead). Led
  // by 0.2 s, the commands of the last metres crept toward the goal (11.1 s).
  TebConfig config;
  config.command_lead = 0.0;
  TimedElasticBand teb(config);
  const Pose2 goal(4.0, 1.0, 0.5);
  const Drive run = drive(teb, {0, 0, 0}, goal, nullptr);
  ASSERT_TRUE(run.reached) << run.poses.back().x() << ", " << run.poses.back().y();
  EXPECT_EQ(run.failures, 0);
  EXPECT_LT((run.poses.back().t - goal.t).norm(), teb.config().xy_goal_tolerance);
  EXPECT_LT(std::abs(wrap_angle(run.poses.back().yaw - goal.yaw)), teb.config().yaw_goal_tolerance);
  // 4.1 m at up to 1 m/s, accelerating at 1 m/s^2: a little over 5 s, well under 10.
  EXPECT_GT(run.time, 4.0);
  EXPECT_LT(run.time, 10.0);
}

TEST(TimedElasticBand, AColdStartBandRespectsTheLimits) {
  for (const char* kinematics : {"omnidirectional", "differential"}) {
    TebConfig config;
    config.kinematics = kinematics;
    TimedElasticBand teb(config);
    ASSERT_TRUE(teb.plan(request(0.0, {0, 0, 0}, {}, {5.0, 2.0, 1.0})).ok());
    const TebBand& band = *teb.band();
    ASSERT_GE(band.size(), 10);
    // Soft limits: the time term pulls each bound a little past its hinge (TEB's trade-off;
    // the command is clipped, see the executed-trajectory test), allow 12%.
    const double slack = 1.12;
    Command previous;  // from rest
    for (int i = 0; i + 1 < band.size(); ++i) {
      const Command v = band.segment_velocity(i);
      EXPECT_LE(v.vx, config.max_vel_x * slack) << kinematics << " segment " << i;
      EXPECT_GE(v.vx, -config.max_vel_x_backwards * slack) << kinematics << " segment " << i;
      EXPECT_LE(std::abs(v.vy), config.max_vel_y * slack) << kinematics << " segment " << i;
      EXPECT_LE(std::abs(v.wz), config.max_vel_theta * slack) << kinematics << " segment " << i;
      const double dt = i == 0 ? band.time_step(0) : 0.5 * (band.time_step(i - 1) + band.time_step(i));
      EXPECT_LE(std::abs(v.vx - previous.vx) / dt, config.acc_lim_x * slack) << kinematics << " segment " << i;
      EXPECT_LE(std::abs(v.vy - previous.vy) / dt, config.acc_lim_y * slack) << kinematics << " segment " << i;
      EXPECT_LE(std::abs(v.wz - previous.wz) / dt, config.acc_lim_theta * slack) << kinematics << " segment " << i;
      previous = v;
    }
    // ... and it stops at the goal.
    const Command last = band.segment_velocity(band.size() - 2);
    EXPECT_LE(std::abs(last.vx) / band.time_step(band.size() - 2), config.acc_lim_x * slack) << kinematics;
    // Time steps stay near dt_ref after resizing.
    for (int i = 0; i + 1 < band.size(); ++i)
      EXPECT_LE(band.time_step(i), config.dt_ref + config.dt_hysteresis + 0.05) << kinematics << " step " << i;
  }
}

TEST(TimedElasticBand, TheExecutedTrajectoryRespectsEveryLimit) {
  OccupancyGrid map = test::open_map(-2, -3, 8, 4);
  test::fill(map, 2.5, -0.3, 3.0, 0.6);
  const DistanceField field(map);
  for (const char* kinematics : {"omnidirectional", "differential"}) {
    TebConfig config;
    config.kinematics = kinematics;
    TimedElasticBand teb(config);
    const Drive run = drive(teb, {0, 0, 0}, {5.0, 2.0, 1.0}, &field);
    ASSERT_TRUE(run.reached) << kinematics;
    Command previous;
    const double tiny = 1e-9;
    for (size_t k = 0; k < run.commands.size(); ++k) {
      const Command& v = run.commands[k];
      EXPECT_LE(v.vx, config.max_vel_x + tiny) << kinematics << " cycle " << k;
      EXPECT_GE(v.vx, -config.max_vel_x_backwards - tiny) << kinematics << " cycle " << k;
      EXPECT_LE(std::abs(v.vy), config.max_vel_y + tiny) << kinematics << " cycle " << k;
      EXPECT_LE(std::abs(v.wz), config.max_vel_theta + tiny) << kinematics << " cycle " << k;
      EXPECT_LE(std::abs(v.vx - previous.vx) / kPeriod, config.acc_lim_x + tiny) << kinematics << " cycle " << k;
      EXPECT_LE(std::abs(v.vy - previous.vy) / kPeriod, config.acc_lim_y + tiny) << kinematics << " cycle " << k;
      EXPECT_LE(std::abs(v.wz - previous.wz) / kPeriod, config.acc_lim_theta + tiny) << kinematics << " cycle " << k;
      if (config.kinematics == "differential") {
        EXPECT_EQ(v.vy, 0.0) << "cycle " << k;
      }
      previous = v;
    }
  }
}

TEST(TimedElasticBand, BendsAwayFromABoxBesideTheWay) {
  OccupancyGrid map = test::open_map(-2, -3, 8, 3);
  test::fill(map, 2.5, 0.1, 3.5, 1.0);  // 0.1 m from the straight line
  const DistanceField field(map);
  TimedElasticBand teb;
  const Drive run = drive(teb, {0, 0, 0}, {6.0, 0.0, 0.0}, &field);
  ASSERT_TRUE(run.reached) << run.poses.back().x() << ", " << run.poses.back().y();
  EXPECT_GT(closest(run, field), teb.config().min_obstacle_dist - 0.05);
}

TEST(TimedElasticBand, PassesABoxOnTheStraightLineWithoutAGlobalPath) {
  // The straight band runs through the box, where the distance field has no slope: only a band
  // started on one side of it (a homotopy candidate) gets around.
  OccupancyGrid map = test::open_map(-2, -3, 8, 3);
  test::fill(map, 2.5, -0.5, 3.5, 0.6);
  const DistanceField field(map);
  TimedElasticBand teb;
  const Drive run = drive(teb, {0, 0, 0}, {6.0, 0.0, 0.0}, &field);
  ASSERT_TRUE(run.reached) << run.poses.back().x() << ", " << run.poses.back().y();
  EXPECT_GT(closest(run, field), teb.config().min_obstacle_dist - 0.05);
}

TEST(TimedElasticBand, PassesABoxFollowingTheGlobalPath) {
  OccupancyGrid map = test::walled_room(-2, -3, 8, 3);
  test::fill(map, 2.5, -0.5, 3.5, 0.5);
  const DistanceField field(map);
  GlobalPlanner global(map);
  const Pose2 start(0, 0, 0), goal(6.0, 0.0, 0.0);
  const GlobalPlan plan = global.plan(start.t, goal.t);
  ASSERT_TRUE(plan.ok());
  TimedElasticBand teb;
  const Drive run = drive(teb, start, goal, &field, plan.path);
  ASSERT_TRUE(run.reached);
  EXPECT_GT(closest(run, field), teb.config().min_obstacle_dist - 0.05);
}

TEST(TimedElasticBand, PassesAOneMetreDoorway) {
  // A wall across the room with a 1 m door off the straight line: the global path leads through.
  OccupancyGrid map = test::walled_room(-2, -3, 8, 3);
  test::fill(map, 2.9, -3.0, 3.1, 0.5);
  test::fill(map, 2.9, 1.5, 3.1, 3.0);
  const DistanceField field(map);
  GlobalPlanner global(map);
  const Pose2 start(0, 0, 0), goal(6.0, 0.0, 0.0);
  const GlobalPlan plan = global.plan(start.t, goal.t);
  ASSERT_TRUE(plan.ok());
  for (const char* kinematics : {"omnidirectional", "differential"}) {
    TebConfig config;
    config.kinematics = kinematics;
    TimedElasticBand teb(config);
    const Drive run = drive(teb, start, goal, &field, plan.path, {}, 300);
    ASSERT_TRUE(run.reached) << kinematics << " at " << run.poses.back().x() << ", " << run.poses.back().y();
    EXPECT_GT(closest(run, field), config.feasibility_min_obstacle_dist) << kinematics;
    bool through = false;
    for (const Pose2& p : run.poses) through = through || (std::abs(p.x() - 3.0) < 0.1 && p.y() > 0.5 && p.y() < 1.5);
    EXPECT_TRUE(through) << kinematics;
  }
}

TEST(TimedElasticBand, RelaxedModelWalksBackwardToAGoalBehind) {
  TimedElasticBand teb;  // omnidirectional: the relaxed front-back constraint
  const Drive run = drive(teb, {0, 0, 0}, {-2.0, 0.0, 0.0}, nullptr);
  ASSERT_TRUE(run.reached);
  EXPECT_LT(run.max_abs_yaw, 0.1);
  for (const Pose2& p : run.poses) EXPECT_NEAR(p.y(), 0.0, 0.05);

  TebConfig standard;
  standard.kinematics = "differential";
  TimedElasticBand differential(standard);
  const Drive turning = drive(differential, {0, 0, 0}, {-2.0, 0.0, 0.0}, nullptr);
  ASSERT_TRUE(turning.reached);
  EXPECT_GT(turning.max_abs_yaw, 2.5) << "turns around";
  // It has turned a quarter before it has moved 0.3 m: it turns first rather than back up.
  bool turned_first = false;
  for (const Pose2& p : turning.poses) {
    if (std::abs(p.yaw) > 0.5 * M_PI) {
      turned_first = p.t.norm() < 0.3;
      break;
    }
  }
  EXPECT_TRUE(turned_first);
  EXPECT_GT(turning.time, run.time + 1.0) << "the turns cost time";
}

TEST(TimedElasticBand, KeepsAwayFromAPersonCrossingItsWay) {
  // The person crosses the straight line at x = 3 m when the robot would get there.
  TimedElasticBand teb;
  const PeopleAt person = walker({3.0, -2.5}, {0.0, 0.8});
  const Drive run = drive(teb, {0, 0, 0}, {6.0, 0.0, 0.0}, nullptr, {}, person);
  ASSERT_TRUE(run.reached);
  double closest_person = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < run.poses.size(); ++k) {
    const Vector2d at = Vector2d(3.0, -2.5) + Vector2d(0.0, 0.8) * (k * kPeriod);
    closest_person = std::min(closest_person, (run.poses[k].t - at).norm());
  }
  EXPECT_GT(closest_person, teb.config().feasibility_min_person_dist);
}

TEST(TimedElasticBand, WarmStartKeepsTheBand) {
  TimedElasticBand teb;
  const Pose2 goal(5.0, 0.0, 0.0);
  const TebResult first = teb.plan(request(0.0, {0, 0, 0}, {}, goal));
  ASSERT_TRUE(first.ok());
  const double before = teb.band()->total_time();
  const Command cmd = first.command;
  const Pose2 moved(cmd.vx * kPeriod, cmd.vy * kPeriod, cmd.wz * kPeriod);
  ASSERT_TRUE(teb.plan(request(kPeriod, moved, cmd, goal)).ok());
  EXPECT_NEAR(teb.band()->total_time(), before - kPeriod, 0.25);
  EXPECT_EQ(teb.band()->pose(0).t, moved.t);
  EXPECT_EQ(teb.band()->pose(teb.band()->size() - 1).t, goal.t);
}

TEST(TimedElasticBand, BrakesToAStopWhenNoBandIsFeasible) {
  // A wall across the whole map 0.1 m beyond the robot's nose, and the goal behind it: every
  // band crosses the wall, and the whole band is checked.
  OccupancyGrid map = test::open_map(-2, -2, 4, 2);
  test::fill(map, 0.45, -2.0, 0.6, 2.0);
  const DistanceField field(map);
  TebConfig config;
  config.feasibility_check_no_poses = 1000;
  TimedElasticBand teb(config);
  const Command moving{0.8, 0.0, 0.5};
  const TebResult result = teb.plan(request(0.0, {0, 0, 0}, moving, {3.0, 0.0, 0.0}, &field));
  EXPECT_EQ(result.status, TebResult::Status::kNoFeasibleBand);
  EXPECT_EQ(teb.band(), nullptr);
  // Slower, by no more than the limits allow in a period.
  EXPECT_NEAR(result.command.vx, 0.8 - teb.config().acc_lim_x * kPeriod, 1e-9);
  EXPECT_NEAR(result.command.wz, 0.5 - teb.config().acc_lim_theta * kPeriod, 1e-9);
}

TEST(TimedElasticBand, ARobotCloserToAWallThanTheCheckAllowsMayLeaveIt) {
  // The base overshot its command: the robot stands at rest with its footprint circles past
  // the wall's cell centres, far closer than feasibility_min_obstacle_dist, and no band can
  // get clear of that within its first poses. One that comes no closer is feasible, and the
  // robot walks on. Held to the floor, every band was infeasible and the robot stood there for
  // good (25 of 80 corridor runs ended 11-16 m short of their goal).
  OccupancyGrid map = test::open_map(-2, -2, 6, 2);
  test::fill(map, -2.0, -2.0, 6.0, -1.1);
  const DistanceField field(map);
  TimedElasticBand teb;
  const Pose2 start(0.0, -0.97, 0.0);
  const teb::Footprint footprint = teb::footprint_of(teb.config());
  const double at_start = teb::footprint_distance(field, {start.x(), start.y(), start.yaw}, footprint);
  ASSERT_LT(at_start, 0.0);
  const TebResult result = teb.plan(request(0.0, start, {}, {4.0, -0.5, 0.0}, &field));
  ASSERT_TRUE(result.ok()) << result.message;
  for (int i = 1; i < teb.band()->size(); ++i)
    EXPECT_GE(teb::footprint_distance(field, teb.band()->pose_vector(i), footprint), at_start - 1e-3) << i;
}

TEST(TimedElasticBand, RejectsBadInputWithoutCrashing) {
  TimedElasticBand teb;
  const Pose2 goal(3.0, 0.0, 0.0);
  EXPECT_EQ(teb.plan(request(0.0, {kNaN, 0, 0}, {}, goal)).status, TebResult::Status::kInvalidInput);
  EXPECT_EQ(teb.plan(request(0.0, {0, 0, 0}, {}, {3.0, kNaN, 0.0})).status, TebResult::Status::kInvalidInput);
  const TebResult bad_velocity = teb.plan(request(0.0, {0, 0, 0}, {kNaN, 0, 0}, goal));
  EXPECT_EQ(bad_velocity.status, TebResult::Status::kInvalidInput);
  EXPECT_EQ(bad_velocity.command.vx, 0.0);
  const std::vector<Vector2d> bad_path{{0, 0}, {kNaN, 1.0}, {3, 0}};
  EXPECT_EQ(teb.plan(request(0.0, {0, 0, 0}, {}, goal, nullptr, bad_path)).status, TebResult::Status::kInvalidInput);

  ASSERT_TRUE(teb.plan(request(1.0, {0, 0, 0}, {}, goal)).ok());
  const TebResult back = teb.plan(request(0.5, {0, 0, 0}, {}, goal));
  EXPECT_EQ(back.status, TebResult::Status::kTimeWentBackwards);
  EXPECT_FALSE(back.message.empty());
  EXPECT_TRUE(teb.plan(request(0.6, {0, 0, 0}, {}, goal)).ok()) << "plans again from the new time";

  // Predictions with NaN, out-of-order times or no samples are skipped and counted.
  std::vector<PredictedPerson> people(3);
  people[0].samples = {{0.0, {kNaN, 1.0}, Eigen::Matrix2d::Identity()}};
  people[1].samples = {{1.0, {1.0, 1.0}, Eigen::Matrix2d::Identity()}, {0.5, {1.0, 1.0}, Eigen::Matrix2d::Identity()}};
  const TebResult skipped = teb.plan(request(0.7, {0, 0, 0}, {}, goal, nullptr, {}, people));
  EXPECT_TRUE(skipped.ok());
  EXPECT_EQ(skipped.skipped_people, 3);

  TebConfig config;
  config.kinematics = "car";
  EXPECT_THROW(TimedElasticBand{config}, std::invalid_argument);
}

TEST(TimedElasticBand, ReportsTheGoalReached) {
  TimedElasticBand teb;
  const TebResult result = teb.plan(request(0.0, {1.0, 1.0, 0.2}, {0.05, 0, 0}, {1.03, 1.0, 0.2}));
  EXPECT_EQ(result.status, TebResult::Status::kGoalReached);
  EXPECT_EQ(result.command.vx, 0.0) << "braked from 0.05 m/s within one period";
}

}  // namespace
}  // namespace stepaside::planning
