// The TimedElasticBand driving a lagged base cycle after cycle, as the Pipeline drives it: the
// scene tests of timed_elastic_band_test.cpp plan once; these close the loop, where a planner
// whose headings or band drift shows up as a rocking, stalling robot.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "planning/timed_elastic_band.hpp"

namespace stepaside::planning {
namespace {

constexpr double kPeriod = 0.1;

// A 2.2 m corridor along x (walls beyond |y| = 1.1 m), the scenarios' corridor.
OccupancyGrid corridor() {
  OccupancyGrid map(360, 52, 0.05, {-2.0, -1.3});
  for (int c = 0; c < map.width; ++c)
    for (int r = 0; r < map.height; ++r)
      if (std::abs(map.center_of(c, r).y()) > 1.1) map.at(c, r) = OccupancyGrid::kOccupied;
  return map;
}

// The base: each command is followed with a first-order lag of 0.2 s, like the simulated Go1's.
struct LaggedBase {
  Pose2 pose;
  Command velocity;
  void follow(const Command& cmd) {
    constexpr double kStep = 0.001, kLag = 0.2;
    for (int i = 0; i < static_cast<int>(kPeriod / kStep); ++i) {
      velocity.vx += kStep / kLag * (cmd.vx - velocity.vx);
      velocity.vy += kStep / kLag * (cmd.vy - velocity.vy);
      velocity.wz += kStep / kLag * (cmd.wz - velocity.wz);
      pose.t += pose.rotation() * Eigen::Vector2d(velocity.vx, velocity.vy) * kStep;
      pose.yaw = wrap_angle(pose.yaw + velocity.wz * kStep);
    }
  }
};

struct ClosedLoopRun {
  std::vector<Pose2> poses;  ///< one per cycle, after the command was applied
  std::vector<double> vx;    ///< the command's vx, one per cycle, m/s
  double max_abs_wz = 0.0;   ///< largest yaw-rate command, rad/s
  int stalled = 0;           ///< cycles whose band the solver did not move (TebResult::stalled)
};

// The robot walks toward a local goal `lookahead` m ahead on the centre line (capped at
// `goal_x`), as the Pipeline's local goal on a global path, on the lagged base.
ClosedLoopRun walk_the_corridor(double start_y, double goal_x, double seconds, double lookahead = 3.0) {
  const OccupancyGrid map = corridor();
  const DistanceField field(map);
  TimedElasticBand teb(TebConfig{});
  LaggedBase base{Pose2(0.0, start_y, 0.0), {}};
  ClosedLoopRun run;
  for (int k = 0; k * kPeriod < seconds; ++k) {
    TebRequest request;
    request.now = k * kPeriod;
    request.start = base.pose;
    request.velocity = base.velocity;
    request.goal = Pose2(std::min(goal_x, base.pose.x() + lookahead), 0.0, 0.0);
    const std::vector<Eigen::Vector2d> path{base.pose.t, request.goal.t};
    request.path = path;
    request.field = &field;
    const TebResult result = teb.plan(request);
    const Command cmd = result.command;
    run.stalled += result.stalled ? 1 : 0;
    run.vx.push_back(cmd.vx);
    run.max_abs_wz = std::max(run.max_abs_wz, std::abs(cmd.wz));
    base.follow(cmd);
    run.poses.push_back(base.pose);
  }
  return run;
}

// A robot 1 cm off the centre line, walking 12 m: the relaxed model's headings are held by
// nothing but the turning cost, and without it this robot rocked by +-0.3 rad, reversed and
// stalled 5 m in.
TEST(TebClosedLoop, WalksStraightDownACorridorFromSlightlyOffCentre) {
  const ClosedLoopRun run = walk_the_corridor(0.01, 12.0, 25.0);
  // 12 m at up to 1 m/s, with the lagged start: ~14 s for a robot that keeps going.
  const auto arrived = std::find_if(run.poses.begin(), run.poses.end(), [](const Pose2& p) { return p.x() > 11.8; });
  ASSERT_NE(arrived, run.poses.end()) << "stalled at x = " << run.poses.back().x();
  const auto arrival = arrived - run.poses.begin();
  EXPECT_LT(static_cast<double>(arrival) * kPeriod, 16.0);
  double max_abs_yaw = 0.0;
  for (const Pose2& p : run.poses) max_abs_yaw = std::max(max_abs_yaw, std::abs(p.yaw));
  EXPECT_LT(max_abs_yaw, 0.1) << "the heading wandered in a straight corridor";
  EXPECT_LT(run.max_abs_wz, 0.4);
  EXPECT_GT(*std::min_element(run.vx.begin(), run.vx.begin() + arrival), -0.05) << "it reversed with the goal ahead";
  // It stops at the goal (TEB's 5 cm tolerance, a little more for the lagged stop).
  EXPECT_NEAR(run.poses.back().x(), 12.0, 0.1);
  EXPECT_NEAR(run.poses.back().y(), 0.0, 0.1);
}

// The local goal moves on with the robot, so the band's last segment grows each cycle while
// its time step stays: its velocity and acceleration hinges take over the cost. With a damping
// floor (min_lm_diagonal) of 0.1 the solver rejected every step in 150 of these 2500 cycles,
// the band froze and the robot rocked behind its frozen poses (in the simulator, 1 m short of
// its goal for 4 s).
TEST(TebClosedLoop, TheSolverKeepsMovingTheBandBehindAGoalThatMovesOn) {
  int stalled = 0, cycles = 0;
  for (const double lookahead : {1.0, 3.0}) {
    for (const double start_y : {-0.3, -0.1, 0.05, 0.2, 0.4}) {
      const ClosedLoopRun run = walk_the_corridor(start_y, 12.0, 25.0, lookahead);
      stalled += run.stalled;
      cycles += static_cast<int>(run.vx.size());
    }
  }
  EXPECT_LE(stalled, 5) << "of " << cycles << " cycles";
}

// A robot standing in the open, told to step 1.5 m to its left without turning (an avoidance
// point beside the way of someone behind it), for 3 s: the sideways commands and the lateral
// positions, one per cycle.
struct StepAside {
  std::vector<double> vy, y;
};
StepAside step_aside(const TebConfig& config, double seconds = 3.0) {
  TimedElasticBand teb(config);
  LaggedBase base;
  StepAside run;
  for (int k = 0; k * kPeriod < seconds; ++k) {
    TebRequest request;
    request.now = k * kPeriod;
    request.start = base.pose;
    request.velocity = base.velocity;
    request.goal = Pose2(0.0, 1.5, 0.0);
    const Command cmd = teb.plan(request).command;
    base.follow(cmd);
    run.vy.push_back(cmd.vy);
    run.y.push_back(base.pose.y());
  }
  return run;
}

// Cycles until `values` first reach `level` (values.size() if never).
std::size_t cycles_to(const std::vector<double>& values, double level) {
  return static_cast<std::size_t>(std::find_if(values.begin(), values.end(), [&](double v) { return v >= level; }) -
                                  values.begin());
}

// While the lagged base speeds up, the band starts at the last command, not at the measured
// velocity that lags it (TebConfig::start_from_command): the command then rises by the
// acceleration limit every cycle. Started at the measured velocity, as teb_local_planner's band
// is, each cycle began where the base lagged behind and the command rose more slowly.
TEST(TebClosedLoop, SpeedsUpAtItsLimitsOnALaggedBase) {
  const TebConfig config;
  const double cruise = config.max_vel_y - config.penalty_epsilon;
  const auto at_limits = static_cast<std::size_t>(std::ceil(cruise / (config.acc_lim_y * config.control_period)));
  const StepAside from_command = step_aside(config);
  EXPECT_LE(cycles_to(from_command.vy, cruise - 1e-6), at_limits);
  // 0.9 m out (a person's and the robot's half widths and 0.5 m of personal space) as soon as
  // the limits allow: max_vel_y reached after max_vel_y / acc_lim_y, the rest at max_vel_y; the
  // lag adds 0.2 s, one control period another 0.1 s, and 0.1 s of slack.
  const double ramp = config.max_vel_y / config.acc_lim_y;
  const double seconds = ramp + (0.9 - 0.5 * config.acc_lim_y * ramp * ramp) / config.max_vel_y + 0.4;
  EXPECT_LE(static_cast<double>(cycles_to(from_command.y, 0.9) + 1) * kPeriod, seconds);
  TebConfig from_measured_config;
  from_measured_config.start_from_command = false;
  from_measured_config.command_lead = 0.0;  // which would make up for some of the lag too
  EXPECT_GT(cycles_to(step_aside(from_measured_config).vy, cruise - 1e-6), at_limits);
}

// The command leads the band by the base's lag (TebConfig::command_lead), so the lagged base
// stops where the band does: 1.5 m sideways at up to 0.65 m/s, 0.018 m past the goal.
// Commanded the band's first segment, the base was still moving at its old speed when the band
// braked: 0.084 m past, and back.
TEST(TebClosedLoop, StopsAtItsGoalOnALaggedBase) {
  const auto overshoot = [](const StepAside& run) {
    return *std::max_element(run.y.begin(), run.y.end()) - 1.5;
  };
  const StepAside led = step_aside(TebConfig{}, 5.0);
  TebConfig unled_config;
  unled_config.command_lead = 0.0;
  const StepAside unled = step_aside(unled_config, 5.0);
  EXPECT_LT(overshoot(led), 0.02);
  EXPECT_GT(overshoot(unled), 2.0 * overshoot(led));
  EXPECT_NEAR(led.y.back(), 1.5, TebConfig{}.xy_goal_tolerance);
}

}  // namespace
}  // namespace stepaside::planning
