#include "planning/orca_planner.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace stepaside::planning {

namespace {

bool finite(const Command& c) { return std::isfinite(c.vx) && std::isfinite(c.vy) && std::isfinite(c.wz); }
bool finite(const Pose2& p) { return p.t.allFinite() && std::isfinite(p.yaw); }

// From `from` toward `to` by at most `step`.
double approach(double from, double to, double step) { return from + std::clamp(to - from, -step, step); }

const OrcaConfig& validated(const OrcaConfig& c, const TebConfig& limits) {
  const auto positive = [](double x) { return std::isfinite(x) && x > 0.0; };
  if (c.obstacle_sectors < 1) throw std::invalid_argument("orca: obstacle_sectors must be >= 1");
  if (!positive(c.goal_slowdown_distance)) throw std::invalid_argument("orca: goal_slowdown_distance must be > 0");
  if (!std::isfinite(c.face_goal_distance) || c.face_goal_distance < 0.0 || !std::isfinite(c.heading_gain) ||
      c.heading_gain < 0.0)
    throw std::invalid_argument("orca: face_goal_distance and heading_gain must be finite and >= 0");
  for (double x : {limits.max_vel_x, limits.max_vel_x_backwards, limits.max_vel_y, limits.max_vel_theta,
                   limits.acc_lim_x, limits.acc_lim_y, limits.acc_lim_theta, limits.control_period,
                   limits.xy_goal_tolerance, limits.yaw_goal_tolerance})
    if (!positive(x))
      throw std::invalid_argument("orca: the velocity and acceleration limits, control_period and goal tolerances "
                                  "must be finite and > 0");
  return c;
}

}  // namespace

std::string_view to_string(OrcaPlan::Status status) {
  switch (status) {
    case OrcaPlan::Status::kOk: return "ok";
    case OrcaPlan::Status::kLeastViolating: return "least_violating";
    case OrcaPlan::Status::kGoalReached: return "goal_reached";
    case OrcaPlan::Status::kInvalidInput: return "invalid_input";
  }
  return "unknown";
}

OrcaPlanner::OrcaPlanner(const OrcaConfig& config, const TebConfig& limits)
    : orca_(validated(config, limits)), limits_(limits) {}

std::vector<Eigen::Vector2d> OrcaPlanner::obstacle_points(const DistanceField& field, const Eigen::Vector2d& robot,
                                                          double range) const {
  const OccupancyGrid& grid = field.grid();
  const int sectors = orca_.config().obstacle_sectors;
  std::vector<double> nearest(static_cast<std::size_t>(sectors), std::numeric_limits<double>::infinity());
  std::vector<Eigen::Vector2d> points(static_cast<std::size_t>(sectors));
  if (grid.empty()) return {};
  // Only the cells of the square around the robot that holds the range.
  const auto index = [&](double x, double origin) { return static_cast<int>(std::floor((x - origin) / grid.resolution)); };
  const int c0 = std::max(0, index(robot.x() - range, grid.origin.x()));
  const int c1 = std::min(grid.width - 1, index(robot.x() + range, grid.origin.x()));
  const int r0 = std::max(0, index(robot.y() - range, grid.origin.y()));
  const int r1 = std::min(grid.height - 1, index(robot.y() + range, grid.origin.y()));
  const double sector_width = 2.0 * M_PI / sectors;
  for (int r = r0; r <= r1; ++r)
    for (int c = c0; c <= c1; ++c) {
      if (grid.at(c, r) != OccupancyGrid::kOccupied) continue;
      // A cell inside an obstacle (all four neighbours occupied) has an occupied neighbour
      // nearer the robot, so in its direction the obstacle begins at the boundary: only
      // boundary cells are kept (known maps have large solid areas; 6x faster on the bench).
      if (grid.occupied(c - 1, r) && grid.occupied(c + 1, r) && grid.occupied(c, r - 1) && grid.occupied(c, r + 1))
        continue;
      const Eigen::Vector2d p = grid.center_of(c, r);
      const Eigen::Vector2d d = p - robot;
      const double distance = d.norm();
      if (distance > range) continue;
      const auto s = std::min(sectors - 1, static_cast<int>((std::atan2(d.y(), d.x()) + M_PI) / sector_width));
      if (distance < nearest[static_cast<std::size_t>(s)]) {
        nearest[static_cast<std::size_t>(s)] = distance;
        points[static_cast<std::size_t>(s)] = p;
      }
    }
  std::vector<Eigen::Vector2d> used;
  for (int s = 0; s < sectors; ++s)
    if (std::isfinite(nearest[static_cast<std::size_t>(s)])) used.push_back(points[static_cast<std::size_t>(s)]);
  return used;
}

std::vector<HalfPlane> OrcaPlanner::velocity_limits(double yaw) const {
  const Eigen::Vector2d ex(std::cos(yaw), std::sin(yaw)), ey(-std::sin(yaw), std::cos(yaw));
  // normal . (v - point) >= 0 with point on the bound and normal pointing inside.
  return {{limits_.max_vel_x * ex, -ex},
          {-limits_.max_vel_x_backwards * ex, ex},
          {limits_.max_vel_y * ey, -ey},
          {-limits_.max_vel_y * ey, ey}};
}

Command OrcaPlanner::within_acceleration(const Command& velocity, const Command& target) const {
  const double h = limits_.control_period;
  return {approach(velocity.vx, target.vx, limits_.acc_lim_x * h), approach(velocity.vy, target.vy, limits_.acc_lim_y * h),
          approach(velocity.wz, target.wz, limits_.acc_lim_theta * h)};
}

OrcaPlan OrcaPlanner::plan(const OrcaRequest& request) const {
  OrcaPlan plan;
  if (!finite(request.start) || !finite(request.goal) || !finite(request.velocity)) {
    plan.message = "non-finite start, goal or velocity: braking";
    if (finite(request.velocity)) plan.command = within_acceleration(request.velocity, Command{});
    return plan;
  }
  const OrcaConfig& c = orca_.config();
  const Pose2& robot = request.start;

  // 1. Toward the goal, slowing down near it.
  const Eigen::Vector2d to_goal = request.goal.t - robot.t;
  const double distance = to_goal.norm();
  const bool at_goal = distance < limits_.xy_goal_tolerance;
  if (!at_goal)
    plan.preferred_velocity = c.max_speed * std::min(1.0, distance / c.goal_slowdown_distance) * to_goal / distance;

  // 2. Static obstacles, 3. the body-frame limits.
  const double cell_radius = request.field ? 0.5 * std::sqrt(2.0) * request.field->grid().resolution : 0.0;
  if (request.field) plan.obstacles = obstacle_points(*request.field, robot.t, orca_.obstacle_range(cell_radius));
  const std::vector<HalfPlane> limits = velocity_limits(robot.yaw);

  std::vector<OrcaNeighbour> people;
  people.reserve(request.people.size());
  for (const prediction::PredictedPerson& p : request.people) people.push_back({p.position, p.velocity, c.person_radius});

  OrcaQuery query;
  query.position = robot.t;
  query.velocity = robot.rotation() * Eigen::Vector2d(request.velocity.vx, request.velocity.vy);
  query.preferred_velocity = plan.preferred_velocity;
  query.people = people;
  query.obstacles = plan.obstacles;
  query.obstacle_radius = cell_radius;
  query.limits = limits;
  query.time_step = limits_.control_period;
  plan.orca = orca_.select(query);

  // 4. The body-frame command, turning toward the goal.
  const double heading = distance > c.face_goal_distance ? std::atan2(to_goal.y(), to_goal.x()) : request.goal.yaw;
  const double heading_error = wrap_angle(heading - robot.yaw);
  const Eigen::Vector2d body = robot.rotation().transpose() * plan.orca.velocity;
  // The limit half-planes already hold unless the fallback had to relax them with the obstacles.
  const Command target{std::clamp(body.x(), -limits_.max_vel_x_backwards, limits_.max_vel_x),
                       std::clamp(body.y(), -limits_.max_vel_y, limits_.max_vel_y),
                       std::clamp(c.heading_gain * heading_error, -limits_.max_vel_theta, limits_.max_vel_theta)};
  plan.command = within_acceleration(request.velocity, target);

  if (plan.orca.status == OrcaResult::Status::kLeastViolating) {
    plan.status = OrcaPlan::Status::kLeastViolating;
    plan.message = plan.orca.message;
  } else if (at_goal && std::abs(wrap_angle(request.goal.yaw - robot.yaw)) < limits_.yaw_goal_tolerance) {
    plan.status = OrcaPlan::Status::kGoalReached;
    plan.message = "goal reached";
  } else {
    plan.status = OrcaPlan::Status::kOk;
  }
  return plan;
}

}  // namespace stepaside::planning
