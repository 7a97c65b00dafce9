#include "planning/orca.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "core/random.hpp"
#include "planning/orca_planner.hpp"
#include "planning/test_maps.hpp"

namespace stepaside::planning {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDt = 0.1;

// --- The linear programs --------------------------------------------------------------------

TEST(OrcaLinearProgram, FindsTheAdmissibleVelocityNearestThePreferredOne) {
  // x <= 0.5 and y >= -0.2, preferred (1, -1), speed disc 2.
  const std::vector<HalfPlane> h{{{0.5, 0.0}, {-1.0, 0.0}}, {{0.0, -0.2}, {0.0, 1.0}}};
  Eigen::Vector2d v;
  EXPECT_FALSE(solve_linear_program_2d(h, 2.0, {1.0, -1.0}, false, v));
  EXPECT_NEAR(v.x(), 0.5, 1e-12);
  EXPECT_NEAR(v.y(), -0.2, 1e-12);
  // A preferred velocity beyond the disc is cut to it.
  EXPECT_FALSE(solve_linear_program_2d({}, 2.0, {3.0, 4.0}, false, v));
  EXPECT_NEAR(v.norm(), 2.0, 1e-12);
}

TEST(OrcaLinearProgram, InfeasibleHalfPlanesGiveTheLeastViolatingVelocity) {
  // x >= 1 and x <= -1 cannot both hold: the best is x = 0, 1 m/s outside each.
  const std::vector<HalfPlane> h{{{1.0, 0.0}, {1.0, 0.0}}, {{-1.0, 0.0}, {-1.0, 0.0}}};
  Eigen::Vector2d v;
  const auto failed = solve_linear_program_2d(h, 2.0, {0.0, 1.0}, false, v);
  ASSERT_TRUE(failed);
  EXPECT_EQ(*failed, 1u);
  v = solve_linear_program_3d(h, 0, *failed, 2.0, v);
  EXPECT_NEAR(v.x(), 0.0, 1e-9);
  EXPECT_NEAR(max_violation(h, v), 1.0, 1e-9);
  // With the first one hard it holds exactly and the other takes all of the violation.
  v = solve_linear_program_3d(h, 1, *failed, 2.0, Eigen::Vector2d(1.0, 0.0));
  EXPECT_GE(v.x(), 1.0 - 1e-9);
  EXPECT_NEAR(h[1].violation(v), 2.0, 1e-9);
}

// --- The ORCA half-plane --------------------------------------------------------------------

// Closest distance between the robot moving at v and a static disc centre p over [0, tau].
double closest_approach(const Eigen::Vector2d& v, const Eigen::Vector2d& p, double tau) {
  const double t = std::clamp(v.dot(p) / std::max(v.squaredNorm(), 1e-12), 0.0, tau);
  return (t * v - p).norm();
}

TEST(OrcaHalfPlane, WithFullResponsibilityNoAdmissibleVelocityHitsAStaticObstacleWithinTheHorizon) {
  // Eq. 5 with s = 1 and a neighbour that stands: the half-plane lies outside VO^tau, so every
  // velocity it admits keeps the discs apart for tau. Random geometries, random test velocities.
  Rng rng(3);
  int admitted = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector2d p(rng.uniform(-4.0, 4.0), rng.uniform(-4.0, 4.0));
    const double r = rng.uniform(0.2, 1.0);
    if (p.norm() <= r) continue;
    const Eigen::Vector2d w(rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0));
    const double tau = rng.uniform(0.5, 5.0);
    const HalfPlane h = orca_half_plane(p, w, r, tau, kDt, 1.0, w);
    EXPECT_NEAR(h.normal.norm(), 1.0, 1e-12);
    for (int k = 0; k < 50; ++k) {
      const Eigen::Vector2d v(rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0));
      if (h.violation(v) > 0.0) continue;
      ++admitted;
      EXPECT_GE(closest_approach(v, p, tau), r - 1e-9) << "p " << p.transpose() << " r " << r << " tau " << tau;
    }
  }
  EXPECT_GT(admitted, 2000) << "the half-planes should admit a good share of the samples";
}

TEST(OrcaHalfPlane, OverlappingNeighboursArePushedApartWithinOneStep) {
  // 0.2 m of overlap: the admitted velocities move away by at least 0.2 m / dt along the line.
  const HalfPlane h = orca_half_plane({0.5, 0.0}, Eigen::Vector2d::Zero(), 0.7, 5.0, kDt, 1.0, Eigen::Vector2d::Zero());
  EXPECT_NEAR(h.normal.x(), -1.0, 1e-12);
  EXPECT_GT(h.violation(Eigen::Vector2d::Zero()), 0.0);
  EXPECT_LE(h.violation(Eigen::Vector2d(-2.0, 0.0)), 1e-12);
}

// --- Agents that all run ORCA ---------------------------------------------------------------

struct Agent {
  Eigen::Vector2d position, velocity = Eigen::Vector2d::Zero(), goal;
};

Eigen::Vector2d toward(const Agent& a, double max_speed) {
  const Eigen::Vector2d d = a.goal - a.position;
  return d.norm() < 1e-9 ? Eigen::Vector2d::Zero() : Eigen::Vector2d(max_speed * std::min(1.0, d.norm()) * d.normalized());
}

struct CrowdRun {
  double min_distance = std::numeric_limits<double>::infinity();
  double max_speed = 0.0;
  bool all_arrived = false;
  double time = 0.0;
};

// Each agent sees the others (reciprocal half) and picks its velocity from the previous step's.
CrowdRun simulate(std::vector<Agent> agents, const Orca& orca, double radius, double duration) {
  CrowdRun run;
  for (double t = 0.0; t < duration; t += kDt) {
    std::vector<Eigen::Vector2d> next;
    for (std::size_t i = 0; i < agents.size(); ++i) {
      std::vector<OrcaNeighbour> others;
      for (std::size_t j = 0; j < agents.size(); ++j)
        if (j != i) others.push_back({agents[j].position, agents[j].velocity, radius});
      OrcaQuery q;
      q.position = agents[i].position;
      q.velocity = agents[i].velocity;
      q.preferred_velocity = toward(agents[i], orca.config().max_speed);
      q.people = others;
      q.time_step = kDt;
      const OrcaResult r = orca.select(q);
      EXPECT_TRUE(r.velocity.allFinite());
      next.push_back(r.velocity);
    }
    bool arrived = true;
    for (std::size_t i = 0; i < agents.size(); ++i) {
      agents[i].velocity = next[i];
      agents[i].position += kDt * next[i];
      run.max_speed = std::max(run.max_speed, next[i].norm());
      arrived = arrived && (agents[i].position - agents[i].goal).norm() < 0.1;
    }
    for (std::size_t i = 0; i < agents.size(); ++i)
      for (std::size_t j = i + 1; j < agents.size(); ++j)
        run.min_distance = std::min(run.min_distance, (agents[i].position - agents[j].position).norm());
    run.time = t + kDt;
    if (arrived) {
      run.all_arrived = true;
      break;
    }
  }
  return run;
}

// Agents of the given radius: the robot's radius is the person's, no margin beyond it.
OrcaConfig agents_config(double radius) {
  OrcaConfig c;
  c.robot_radius = radius;
  c.person_radius = radius;
  c.safety_margin = 0.0;
  c.time_horizon = 3.0;
  return c;
}

TEST(Orca, TwoAgentsHeadOnSwapPlacesWithoutCollision) {
  const double radius = 0.3;
  const Orca orca(agents_config(radius));
  // 5 cm off the common line: exactly aligned, both brake symmetrically and meet at a standstill
  // (see the circle test).
  const CrowdRun run = simulate({{{-4.0, 0.05}, Eigen::Vector2d::Zero(), {4.0, 0.05}},
                                 {{4.0, 0.0}, Eigen::Vector2d::Zero(), {-4.0, 0.0}}},
                                orca, radius, 20.0);
  EXPECT_TRUE(run.all_arrived) << "after " << run.time << " s";
  EXPECT_GE(run.min_distance, 2.0 * radius - 1e-6);
  EXPECT_LE(run.max_speed, orca.config().max_speed + 1e-9);
}

TEST(Orca, EightAgentsOnACircleAllReachTheAntipodesWithoutCollision) {
  const double radius = 0.3;
  const Orca orca(agents_config(radius));
  // Each start a few centimetres off the circle: in exact symmetry ORCA's agents all brake in
  // the centre together (a known deadlock of reciprocal avoidance), which no real crowd has.
  Rng rng(11);
  std::vector<Agent> agents;
  for (int i = 0; i < 8; ++i) {
    const double a = 2.0 * M_PI * i / 8.0;
    const Eigen::Vector2d p = 4.0 * Eigen::Vector2d(std::cos(a), std::sin(a));
    agents.push_back({p + Eigen::Vector2d(rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05)), Eigen::Vector2d::Zero(), -p});
  }
  const CrowdRun run = simulate(agents, orca, radius, 40.0);
  EXPECT_TRUE(run.all_arrived) << "after " << run.time << " s";
  EXPECT_GE(run.min_distance, 2.0 * radius - 1e-6);
}

// --- The robot controller -------------------------------------------------------------------

// The robot executes each command exactly for one control period.
Pose2 advance(const Pose2& pose, const Command& cmd) {
  const Eigen::Vector2d v = pose.rotation() * Eigen::Vector2d(cmd.vx, cmd.vy);
  return {pose.t + kDt * v, wrap_angle(pose.yaw + kDt * cmd.wz)};
}

TEST(OrcaPlanner, PassesAPersonComingHeadOnWhoDoesNotGiveWay) {
  const OrcaPlanner planner;
  const double contact = planner.config().robot_radius + planner.config().person_radius;
  Pose2 robot(0.0, 0.0, 0.0);
  Command velocity;
  prediction::PredictedPerson person{1, {10.0, 0.0}, {-1.3, 0.0}};
  double min_distance = std::numeric_limits<double>::infinity();
  bool arrived = false;
  for (int k = 0; k < 250 && !arrived; ++k) {
    OrcaRequest request;
    request.start = robot;
    request.velocity = velocity;
    request.goal = Pose2(10.0, 0.0, 0.0);
    request.people = std::span<const prediction::PredictedPerson>(&person, 1);
    const OrcaPlan plan = planner.plan(request);
    ASSERT_NE(plan.status, OrcaPlan::Status::kInvalidInput);
    velocity = plan.command;
    robot = advance(robot, velocity);
    person.position += kDt * person.velocity;  // walks straight on, through where the robot was
    min_distance = std::min(min_distance, (robot.t - person.position).norm());
    arrived = plan.status == OrcaPlan::Status::kGoalReached;
  }
  EXPECT_GE(min_distance, contact) << "the robot took all of the avoidance in the end";
  EXPECT_TRUE(arrived) << "robot at " << robot.t.transpose();
}

TEST(OrcaPlanner, NeverCrossesAStaticWallBetweenItAndTheGoal) {
  // A 6 m wall across the way at x in [2, 2.2]: the goal behind it is unreachable.
  OccupancyGrid map = test::open_map(-5.0, -5.0, 5.0, 5.0);
  test::fill(map, 2.0, -3.0, 2.2, 3.0);
  const DistanceField field(map);
  const OrcaPlanner planner;
  Pose2 robot(0.0, 0.3, 0.0);
  Command velocity;
  double closest = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 150; ++k) {
    OrcaRequest request;
    request.start = robot;
    request.velocity = velocity;
    request.goal = Pose2(4.0, 0.0, 0.0);
    request.field = &field;
    const OrcaPlan plan = planner.plan(request);
    ASSERT_EQ(plan.status, OrcaPlan::Status::kOk) << plan.message;
    EXPECT_FALSE(plan.obstacles.empty());
    velocity = plan.command;
    robot = advance(robot, velocity);
    closest = std::min(closest, field.distance(robot.t));
  }
  EXPECT_LT(robot.x(), 2.0);
  // Cell centres are 0.025 m inside the wall's face.
  EXPECT_GE(closest + 0.025, planner.config().robot_radius) << "robot at " << robot.t.transpose();
}

TEST(OrcaPlanner, KeepsOffTheWallsOfACorridorWhilePassingAPerson) {
  // A 2.4 m corridor, a person walking straight at the robot 0.1 m off its centre line: there is
  // little room, the people's constraints become infeasible for a while, and the fallback
  // relaxes only them: the walls stay hard.
  OccupancyGrid map = test::open_map(-2.0, -2.5, 13.0, 2.5);
  test::fill(map, -2.0, -2.5, 13.0, -1.2);
  test::fill(map, -2.0, 1.2, 13.0, 2.5);
  const DistanceField field(map);
  const OrcaPlanner planner;
  Pose2 robot(0.0, 0.0, 0.0);
  Command velocity;
  prediction::PredictedPerson person{1, {10.0, 0.1}, {-1.3, 0.0}};
  double closest_wall = std::numeric_limits<double>::infinity();
  bool fallback = false, arrived = false;
  for (int k = 0; k < 200 && !arrived; ++k) {
    OrcaRequest request;
    request.start = robot;
    request.velocity = velocity;
    request.goal = Pose2(10.0, 0.0, 0.0);
    request.field = &field;
    request.people = std::span<const prediction::PredictedPerson>(&person, 1);
    const OrcaPlan plan = planner.plan(request);
    EXPECT_FALSE(plan.orca.hard_relaxed);
    fallback = fallback || plan.orca.fallback;
    velocity = plan.command;
    robot = advance(robot, velocity);
    person.position += kDt * person.velocity;
    closest_wall = std::min(closest_wall, field.distance(robot.t));
    arrived = plan.status == OrcaPlan::Status::kGoalReached;
  }
  EXPECT_TRUE(fallback) << "the scene should squeeze the robot";
  EXPECT_GE(closest_wall + 0.025, planner.config().robot_radius);
  EXPECT_TRUE(arrived) << "robot at " << robot.t.transpose();
}

TEST(OrcaPlanner, RespectsTheSpeedAccelerationAndBodyFrameLimits) {
  const TebConfig limits;
  const OrcaPlanner planner(OrcaConfig{}, limits);
  // Facing +y with the goal far along +x: the robot would walk sideways, at most max_vel_y,
  // while it turns, and it may change its velocity only within the acceleration limits.
  Pose2 robot(0.0, 0.0, M_PI / 2.0);
  Command velocity{0.2, 0.0, 0.0};
  OrcaRequest request;
  request.goal = Pose2(100.0, 0.0, 0.0);
  for (int k = 0; k < 60; ++k) {
    request.start = robot;
    request.velocity = velocity;
    const OrcaPlan plan = planner.plan(request);
    ASSERT_TRUE(plan.ok()) << plan.message;
    EXPECT_LE(plan.orca.velocity.norm(), planner.config().max_speed + 1e-9);
    const Command& c = plan.command;
    EXPECT_LE(c.vx, limits.max_vel_x + 1e-9);
    EXPECT_GE(c.vx, -limits.max_vel_x_backwards - 1e-9);
    EXPECT_LE(std::abs(c.vy), limits.max_vel_y + 1e-9);
    EXPECT_LE(std::abs(c.wz), limits.max_vel_theta + 1e-9);
    EXPECT_LE(std::abs(c.vx - velocity.vx), limits.acc_lim_x * limits.control_period + 1e-9);
    EXPECT_LE(std::abs(c.vy - velocity.vy), limits.acc_lim_y * limits.control_period + 1e-9);
    EXPECT_LE(std::abs(c.wz - velocity.wz), limits.acc_lim_theta * limits.control_period + 1e-9);
    velocity = c;
    robot = advance(robot, velocity);
  }
  EXPECT_NEAR(robot.yaw, 0.0, 0.05) << "turned to face the goal";
  EXPECT_NEAR(velocity.vx, limits.max_vel_x, 1e-6) << "then walks at full speed toward it";
}

TEST(Orca, SurroundedTheFallbackReturnsTheLeastViolatingVelocity) {
  // Eight people 0.8 m around the robot, all walking at it: no velocity meets every half-plane.
  const Orca orca;
  std::vector<OrcaNeighbour> people;
  for (int i = 0; i < 8; ++i) {
    const double a = 2.0 * M_PI * i / 8.0 + 0.1;
    const Eigen::Vector2d dir(std::cos(a), std::sin(a));
    people.push_back({0.8 * dir + Eigen::Vector2d(0.05, 0.0), -1.0 * dir, 0.3});
  }
  OrcaQuery q;
  q.preferred_velocity = {1.0, 0.0};
  q.people = people;
  const OrcaResult r = orca.select(q);
  ASSERT_EQ(r.status, OrcaResult::Status::kLeastViolating) << "the scene should be infeasible";
  EXPECT_TRUE(r.fallback);
  EXPECT_EQ(r.people_constraints, 8);
  ASSERT_TRUE(r.velocity.allFinite());
  EXPECT_LE(r.velocity.norm(), orca.config().max_speed + 1e-9);
  // No velocity of the disc (on a 1 cm grid) violates the worst constraint by less.
  double best = std::numeric_limits<double>::infinity();
  for (double x = -1.0; x <= 1.0; x += 0.01)
    for (double y = -1.0; y <= 1.0; y += 0.01)
      if (x * x + y * y <= 1.0) best = std::min(best, max_violation(r.constraints, {x, y}));
  EXPECT_GT(best, 0.0);
  EXPECT_LE(r.max_violation, best + 1e-9);
  EXPECT_NEAR(r.max_violation, max_violation(r.constraints, r.velocity), 1e-12);
}

TEST(Orca, KeepsObstaclesHardWhenOnlyThePeopleConflict) {
  // A wall point right ahead and people closing in from every side: the fallback relaxes the
  // people only, so the velocity still never walks into the obstacle's velocity obstacle.
  const Orca orca;
  std::vector<OrcaNeighbour> people;
  for (int i = 0; i < 6; ++i) {
    const double a = 2.0 * M_PI * i / 6.0 + 0.3;
    const Eigen::Vector2d dir(std::cos(a), std::sin(a));
    people.push_back({0.9 * dir, -0.8 * dir, 0.3});
  }
  const std::vector<Eigen::Vector2d> wall{{0.6, 0.0}};
  OrcaQuery q;
  q.preferred_velocity = {1.0, 0.0};
  q.people = people;
  q.obstacles = wall;
  const OrcaResult r = orca.select(q);
  ASSERT_TRUE(r.fallback);
  EXPECT_FALSE(r.hard_relaxed);
  EXPECT_EQ(r.obstacle_constraints, 1);
  for (int i = 0; i < r.limit_constraints + r.obstacle_constraints; ++i)
    EXPECT_LE(r.constraints[static_cast<std::size_t>(i)].violation(r.velocity), 1e-9);
}

TEST(Orca, RejectsNonFiniteInputCleanly) {
  const Orca orca;
  OrcaQuery q;
  q.position = {kNaN, 0.0};
  OrcaResult r = orca.select(q);
  EXPECT_EQ(r.status, OrcaResult::Status::kInvalidInput);
  EXPECT_EQ(r.velocity, Eigen::Vector2d::Zero());
  EXPECT_FALSE(r.message.empty());

  // A person or an obstacle that is not finite is skipped and counted; the rest still count.
  const std::vector<OrcaNeighbour> people{{{kNaN, 1.0}, {0.0, 0.0}, 0.3}, {{2.0, 0.0}, {-1.0, 0.0}, 0.3}};
  const std::vector<Eigen::Vector2d> obstacles{{0.0, kNaN}, {0.0, 1.0}};
  q = OrcaQuery{};
  q.preferred_velocity = {1.0, 0.0};
  q.people = people;
  q.obstacles = obstacles;
  r = orca.select(q);
  EXPECT_EQ(r.status, OrcaResult::Status::kOk);
  EXPECT_EQ(r.skipped_people, 1);
  EXPECT_EQ(r.skipped_obstacles, 1);
  EXPECT_EQ(r.people_constraints, 1);
  EXPECT_EQ(r.obstacle_constraints, 1);
  EXPECT_TRUE(r.velocity.allFinite());

  // The controller brakes on a non-finite pose or goal, and stops on a non-finite velocity.
  const OrcaPlanner planner;
  OrcaRequest request;
  request.start = Pose2(0.0, kNaN, 0.0);
  request.velocity = Command{0.5, 0.0, 0.0};
  OrcaPlan plan = planner.plan(request);
  EXPECT_EQ(plan.status, OrcaPlan::Status::kInvalidInput);
  EXPECT_GT(plan.command.vx, 0.0);
  EXPECT_LT(plan.command.vx, 0.5);
  request.start = Pose2();
  request.velocity = Command{kNaN, 0.0, 0.0};
  plan = planner.plan(request);
  EXPECT_EQ(plan.status, OrcaPlan::Status::kInvalidInput);
  EXPECT_EQ(plan.command.vx, 0.0);

  OrcaConfig bad;
  bad.time_horizon = kNaN;
  EXPECT_THROW(Orca{bad}, std::invalid_argument);
  bad = OrcaConfig{};
  bad.responsibility = 0.0;
  EXPECT_THROW(Orca{bad}, std::invalid_argument);
  bad = OrcaConfig{};
  bad.obstacle_sectors = 0;
  EXPECT_THROW(OrcaPlanner{bad}, std::invalid_argument);
}

}  // namespace
}  // namespace stepaside::planning
