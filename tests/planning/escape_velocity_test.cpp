#include "planning/escape_velocity.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "planning/teb_obstacle_term.hpp"
#include "planning/timed_elastic_band.hpp"
#include "test_maps.hpp"

namespace stepaside::planning {
namespace {

using Eigen::Vector2d;

constexpr double kPeriod = 0.1;

// A person at constant velocity, predicted exactly for 3 s from `now`.
PredictedPerson walker(const Vector2d& at_zero, const Vector2d& velocity, Time now) {
  PredictedPerson person;
  for (int k = 0; k <= 30; ++k) {
    const Time t = now + 0.1 * k;
    person.samples.push_back({t, at_zero + velocity * t, 0.01 * Eigen::Matrix2d::Identity()});
  }
  return person;
}

struct Outcome {
  double closest = std::numeric_limits<double>::infinity();  ///< robot centre to person, m
  double closest_wall = std::numeric_limits<double>::infinity();  ///< footprint circles to walls, m
  int escaping = 0;  ///< cycles that escaped
};

// The robot stands at the origin facing +x; each cycle it takes escape_velocity()'s command
// (a base that does exactly what it is told) while the person walks on, blind to it.
Outcome stand_in_the_way(const Vector2d& from, const Vector2d& velocity, const TebConfig& config,
                         teb::Kinematics model, const DistanceField* field = nullptr) {
  Outcome out;
  Pose2 pose(0.0, 0.0, 0.0);
  Command previous;
  for (int k = 0; k < 40; ++k) {
    const Time now = k * kPeriod;
    const PredictedPerson person = walker(from, velocity, now);
    const Escape e = escape_velocity({now, pose, previous, field, {&person, 1}}, config, model);
    out.escaping += e.escaping ? 1 : 0;
    previous = e.command;
    pose.t += pose.rotation() * Vector2d(e.command.vx, e.command.vy) * kPeriod;
    pose.yaw += e.command.wz * kPeriod;
    out.closest = std::min(out.closest, (pose.t - (from + velocity * (now + kPeriod))).norm());
    if (field)
      out.closest_wall = std::min(out.closest_wall, teb::footprint_distance(*field, Eigen::Vector3d(pose.x(), pose.y(), pose.yaw),
                                                                             teb::footprint_of(config)));
  }
  return out;
}

TEST(EscapeVelocity, StepsOutOfTheWayOfSomeoneWalkingAtTheRobot) {
  // Head-on at 1.3 m/s from 2.6 m, 0.1 m off the robot's centre line: braking, the person walks
  // into the robot; escaping, the robot keeps them about min_person_dist (0.7 m) from its centre.
  const TebConfig config;
  TebConfig braking = config;
  braking.escape_horizon = 0.0;
  const Vector2d from(2.6, 0.1), velocity(-1.3, 0.0);
  const Outcome stopped = stand_in_the_way(from, velocity, braking, teb::Kinematics::kOmnidirectional);
  EXPECT_EQ(stopped.escaping, 0);
  EXPECT_LT(stopped.closest, 0.15);
  const Outcome escaped = stand_in_the_way(from, velocity, config, teb::Kinematics::kOmnidirectional);
  EXPECT_GT(escaped.escaping, 0);
  EXPECT_GT(escaped.closest, 0.65);
}

TEST(EscapeVelocity, BrakesWhenNobodyComesNear) {
  const TebConfig config;
  const Command moving{0.5, 0.2, 0.3};
  // Walking away, and walking past 3 m to the side.
  for (const auto& [from, velocity] : {std::pair{Vector2d(1.0, 0.0), Vector2d(1.3, 0.0)},
                                       std::pair{Vector2d(-3.0, 3.0), Vector2d(1.3, 0.0)}}) {
    const PredictedPerson person = walker(from, velocity, 0.0);
    const Escape e = escape_velocity({0.0, Pose2(), moving, nullptr, {&person, 1}}, config,
                                     teb::Kinematics::kOmnidirectional);
    EXPECT_FALSE(e.escaping);
    // The braking step of TimedElasticBand: each axis toward zero by its acceleration limit.
    EXPECT_NEAR(e.command.vx, 0.5 - config.acc_lim_x * kPeriod, 1e-12);
    EXPECT_NEAR(e.command.vy, 0.2 - config.acc_lim_y * kPeriod, 1e-12);
    EXPECT_NEAR(e.command.wz, 0.3 - config.acc_lim_theta * kPeriod, 1e-12);
  }
  const Escape alone = escape_velocity({0.0, Pose2(), moving, nullptr, {}}, config, teb::Kinematics::kOmnidirectional);
  EXPECT_FALSE(alone.escaping);
  EXPECT_TRUE(std::isinf(alone.clearance));
}

TEST(EscapeVelocity, KeepsOffTheWallsOfACorridor) {
  // A 2.2 m corridor along x, the robot on its centre line and a person coming down it: the
  // escape goes to one side, stops short of the wall, and lets the person pass.
  const OccupancyGrid map = test::walled_room(-6.0, -1.3, 6.0, 1.3);
  const DistanceField field(map);
  const TebConfig config;
  const Outcome out =
      stand_in_the_way({3.0, 0.0}, {-1.3, 0.0}, config, teb::Kinematics::kOmnidirectional, &field);
  EXPECT_GT(out.escaping, 0);
  EXPECT_GT(out.closest, 0.65);
  EXPECT_GE(out.closest_wall, config.feasibility_min_obstacle_dist - 0.01);
}

TEST(EscapeVelocity, DifferentialRobotsEscapeAheadOrBackOnly) {
  const TebConfig config;
  // Someone crossing from the left, aimed at the robot.
  const PredictedPerson person = walker({0.0, 2.0}, {0.0, -1.3}, 0.0);
  const Escape e = escape_velocity({0.0, Pose2(), Command{}, nullptr, {&person, 1}}, config,
                                   teb::Kinematics::kDifferential);
  EXPECT_TRUE(e.escaping);
  EXPECT_EQ(e.command.vy, 0.0);
  EXPECT_NE(e.command.vx, 0.0);
}

TEST(TimedElasticBand, EscapesInsteadOfBrakingWhenSomeoneComesAndNoBandIsFeasible) {
  // The goal lies behind a wall across the whole map, 0.1 m beyond the robot's nose (no band
  // can start there), and a person walks at the robot along the wall: the planner reports the
  // escape and moves along the wall, not into it.
  OccupancyGrid map = test::open_map(-4, -3, 4, 3);
  test::fill(map, 0.45, -3.0, 0.6, 3.0);
  const DistanceField field(map);
  TimedElasticBand teb;
  const PredictedPerson person = walker({-0.2, 2.5}, {0.0, -1.3}, 0.0);
  TebRequest r;
  r.start = Pose2(0.0, 0.0, 0.0);
  r.goal = Pose2(3.0, 0.0, 0.0);
  r.field = &field;
  r.people = {&person, 1};
  const TebResult result = teb.plan(r);
  EXPECT_EQ(result.status, TebResult::Status::kEscaping) << result.message;
  EXPECT_EQ(teb.band(), nullptr);
  EXPECT_LE(result.command.vx, 1e-9);  // not toward the wall
  EXPECT_GT(std::hypot(result.command.vx, result.command.vy), 0.05);
}

TEST(TimedElasticBand, RejectsEscapeSettingsItCannotUse) {
  for (const double horizon : {-1.0, 100.0, std::numeric_limits<double>::quiet_NaN()}) {
    TebConfig c;
    c.escape_horizon = horizon;
    EXPECT_THROW(TimedElasticBand{c}, std::invalid_argument) << horizon;
  }
  TebConfig c;
  c.escape_directions = 0;
  EXPECT_THROW(TimedElasticBand{c}, std::invalid_argument);
}

}  // namespace
}  // namespace stepaside::planning
