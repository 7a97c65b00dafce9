#include "planning/avoidance_point_selector.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "core/random.hpp"
#include "planning/way_out.hpp"

namespace stepaside::planning {

const char* to_string(AvoidanceOutcome outcome) {
  switch (outcome) {
    case AvoidanceOutcome::kSelected: return "selected";
    case AvoidanceOutcome::kFallbackRetreatAlongPath: return "fallback: retreat along the way the robot came";
    case AvoidanceOutcome::kFallbackAwayFromPeople: return "fallback: retreat away from the people";
    case AvoidanceOutcome::kFallbackStay: return "fallback: stay";
  }
  return "unknown";
}

AvoidancePointSelector::AvoidancePointSelector(const AvoidancePointConfig& c) : config_(c) {
  const auto non_negative = [](double x) { return std::isfinite(x) && x >= 0.0; };
  if (c.samples < 0) throw std::invalid_argument("avoidance point: samples must be >= 0");
  if (!non_negative(c.rrt_step) || c.rrt_step == 0.0) throw std::invalid_argument("avoidance point: rrt_step must be > 0");
  if (!non_negative(c.sample_radius) || c.sample_radius == 0.0)
    throw std::invalid_argument("avoidance point: sample_radius must be > 0");
  if (!non_negative(c.w_safe) || !non_negative(c.w_dist) || !non_negative(c.w_pot) || !non_negative(c.w_hyst) ||
      !non_negative(c.safety_saturation) || !non_negative(c.fallback_distance) || !non_negative(c.fallback_lane) ||
      !non_negative(c.fallback_lane_tolerance) || !non_negative(c.fallback_horizon) ||
      !(c.people_potential_saturation >= 0.0))
    throw std::invalid_argument(
        "avoidance point: weights, safety_saturation, people_potential_saturation, fallback_distance, fallback_lane, "
        "fallback_lane_tolerance and fallback_horizon must be >= 0");
  if (c.fallback_directions < 1) throw std::invalid_argument("avoidance point: fallback_directions must be >= 1");
  if (!non_negative(c.fallback_speed) || c.fallback_speed == 0.0)
    throw std::invalid_argument("avoidance point: fallback_speed must be > 0");
}

AvoidanceCandidate AvoidancePointSelector::score(const LocalCostmap& costmap, const PotentialField& field,
                                                 const AvoidanceRequest& request, const Eigen::Vector2d& x,
                                                 double path_length) const {
  AvoidanceCandidate c;
  c.position = x;
  c.safety = std::min(costmap.people_field().distance(x), config_.safety_saturation);
  c.distance = path_length;
  // The people's U_rep grows as 1/d^2 towards the infeasible band. Uncapped, it was the whole
  // of Q next to a person's path: by a corridor wall, x* jumped metres along the wall for a few
  // centimetres more distance from a predicted path (one angled by the person's swerve, or the
  // tip of their swept footprint), and the robot backed away in front of the people. Close to
  // people, S and feasibility already say how close; U keeps the goal's pull and the walls.
  c.potential = field.attractive(x) + field.repulsive_static(costmap.static_field().distance(x)) +
                std::min(field.repulsive(costmap.people_field().distance(x)), config_.people_potential_saturation);
  c.hysteresis = request.previous_point ? (x - *request.previous_point).norm() : 0.0;
  c.score = config_.w_safe * c.safety - config_.w_dist * c.distance - config_.w_pot * c.potential -
            config_.w_hyst * c.hysteresis;  // equation 8
  return c;
}

namespace {

// A uniform point in the disc of `radius` around `centre`, clipped to the grid's extent (a
// point drawn in the disc outside the grid is drawn again; after a few misses, a point
// anywhere on the grid).
Eigen::Vector2d uniform_near(const OccupancyGrid& grid, const Eigen::Vector2d& centre, double radius, Rng& rng) {
  const Eigen::Vector2d lo = grid.origin, hi = grid.extent_max();
  for (int attempt = 0; attempt < 8; ++attempt) {
    const double r = radius * std::sqrt(rng.uniform(0.0, 1.0));
    const double a = rng.uniform(-M_PI, M_PI);
    const Eigen::Vector2d x = centre + r * Eigen::Vector2d(std::cos(a), std::sin(a));
    if ((x.array() >= lo.array()).all() && (x.array() < hi.array()).all()) return x;
  }
  return {rng.uniform(lo.x(), hi.x()), rng.uniform(lo.y(), hi.y())};
}

}  // namespace

void AvoidancePointSelector::sample_direct(const LocalCostmap& costmap, const PotentialField& field,
                                           const AvoidanceRequest& request, AvoidanceChoice& choice) const {
  Rng rng(static_cast<std::uint64_t>(config_.seed));
  for (int i = 0; i < config_.samples; ++i) {
    const Eigen::Vector2d x = uniform_near(costmap.grid(), request.robot, config_.sample_radius, rng);
    if (!field.feasible(x)) {
      ++choice.rejected_infeasible;
    } else if (!field.path_feasible(request.robot, x)) {
      ++choice.rejected_path;
    } else {
      choice.candidates.push_back(score(costmap, field, request, x, (x - request.robot).norm()));
    }
  }
}

void AvoidancePointSelector::sample_tree(const LocalCostmap& costmap, const PotentialField& field,
                                         const AvoidanceRequest& request, AvoidanceChoice& choice) const {
  Rng rng(static_cast<std::uint64_t>(config_.seed));
  // Node 0 of the tree is the robot; candidate k is node k + 1 (the robot itself is scored
  // apart, by select()).
  std::vector<Eigen::Vector2d> nodes = {request.robot};
  std::vector<double> cost = {0.0};
  for (int i = 0; i < config_.samples; ++i) {
    const Eigen::Vector2d target = uniform_near(costmap.grid(), request.robot, config_.sample_radius, rng);
    std::size_t nearest = 0;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t n = 0; n < nodes.size(); ++n) {
      const double d2 = (nodes[n] - target).squaredNorm();
      if (d2 < best) {
        best = d2;
        nearest = n;
      }
    }
    const Eigen::Vector2d from = nodes[nearest];
    const double length = std::min(std::sqrt(best), config_.rrt_step);
    if (length < 1e-9) continue;
    const Eigen::Vector2d x = from + length * (target - from).normalized();
    if (!field.feasible(x)) {
      ++choice.rejected_infeasible;
    } else if (!field.path_feasible(from, x)) {
      ++choice.rejected_path;
    } else {
      nodes.push_back(x);
      cost.push_back(cost[nearest] + length);
      AvoidanceCandidate c = score(costmap, field, request, x, cost.back());
      c.parent = static_cast<int>(nearest) - 1;
      choice.candidates.push_back(c);
    }
  }
}

void AvoidancePointSelector::fall_back(const LocalCostmap& costmap, const PotentialField& field,
                                       const AvoidanceRequest& request, AvoidanceChoice& choice) const {
  const Eigen::Vector2d robot = request.robot;
  std::ostringstream why;
  why << "no feasible avoidance point (" << choice.rejected_infeasible << " samples infeasible, "
      << choice.rejected_path << " blocked on the way)";
  if (!robot.allFinite()) {
    choice.outcome = AvoidanceOutcome::kFallbackStay;
    choice.point = robot;
    choice.path = {robot};
    choice.message = "robot position not finite: staying";
    return;
  }
  // Back along the robot's recent positions, newest first, for fallback_distance.
  double left = config_.fallback_distance;
  std::vector<Eigen::Vector2d> path = {robot};
  for (auto it = request.came_from.rbegin(); it != request.came_from.rend() && left > 0.0; ++it) {
    if (!it->allFinite()) continue;
    const Eigen::Vector2d step = *it - path.back();
    const double length = step.norm();
    if (length < 1e-9) continue;
    path.push_back(length <= left ? *it : Eigen::Vector2d(path.back() + (left / length) * step));
    left -= length;
  }
  // Unless the way back leads into someone's path: ahead of them by no more than they walk in
  // fallback_horizon (the people who matter to the swept footprints), in one of two ways.
  // - Toward someone catching up from behind: a robot that had walked on away from them turned
  //   back into them (crowd_replay, truth perception: in 8 of 16 runs with contact over 120
  //   seeds the fallback's point lay toward the person in the last 1-2 s). Only people walking
  //   the way the robot faces count here. A corridor's oncoming people walk against it, and after
  //   backing up from them by the wall the way back (toward them, alongside their path) is what
  //   lets the robot go on: counting them too, corridor_multi reached its goal in 13 instead of
  //   18 of 20 runs with full perception.
  // - Into the lane of anyone coming closer: ahead of them, the way back ends on the other side
  //   of the line they walk than the robot stands (it crossed it), or within fallback_lane of
  //   it and more than fallback_lane_tolerance nearer to it than the robot stands. By the corridor's wall the way back was the side step the robot
  //   had come by, and it led to the centre line in front of three oncoming people
  //   (corridor_multi, truth perception, bench seed 19: 0.30 m). The tolerance lets a way back
  //   along the wall through someone's heading drift.
  const Eigen::Vector2d facing(std::cos(request.robot_yaw), std::sin(request.robot_yaw));
  const auto into_someones_path = [&](const Eigen::Vector2d& end) {
    for (const prediction::PredictedPerson& person : request.people) {
      if (!person.position.allFinite() || !person.velocity.allFinite()) continue;
      const double speed = person.velocity.norm();
      if (speed < 1e-6 || person.velocity.dot(robot - person.position) <= 0.0) continue;  // not coming closer
      const Eigen::Vector2d along = person.velocity / speed;
      const double u = (end - person.position).dot(along);
      if (u <= 0.0 || u > speed * config_.fallback_horizon) continue;  // behind them, or beyond the horizon
      // Signed distance from their line, positive on their left.
      const auto offset = [&](const Eigen::Vector2d& x) {
        const Eigen::Vector2d e = x - person.position;
        return along.x() * e.y() - along.y() * e.x();
      };
      const double from_robot = offset(robot), from_end = offset(end);
      if (from_robot * from_end < 0.0) return true;  // ends across their line
      const double lateral = std::abs(from_end);
      if (lateral >= config_.fallback_lane) continue;
      if (lateral < std::abs(from_robot) - config_.fallback_lane_tolerance) return true;  // into their lane
      const bool catching_up = person.velocity.dot(facing) > 0.0;  // false with no heading
      if (catching_up && (end - person.position).norm() < (robot - person.position).norm()) return true;
    }
    return false;
  };
  if (path.size() > 1 && !into_someones_path(path.back())) {
    choice.outcome = AvoidanceOutcome::kFallbackRetreatAlongPath;
    choice.path = path;
    choice.point = path.back();
    why << ": retreating " << (config_.fallback_distance - std::max(0.0, left)) << " m along the way the robot came";
    choice.message = why.str();
    return;
  }
  if (path.size() > 1) why << " (the way the robot came leads into someone's path)";
  // Out of the people's way (way_out.hpp), the directions tried from straight away from where
  // they stand, nearest weighted most: with nobody's motion near any way, that one.
  Eigen::Vector2d away = Eigen::Vector2d::Zero();
  for (const prediction::PredictedPerson& person : request.people) {
    if (!person.position.allFinite()) continue;
    const Eigen::Vector2d e = robot - person.position;
    const double d = e.norm();
    if (d > 1e-6) away += e / (d * (1.0 + d));
  }
  const double threshold = field.config().infeasible_threshold;
  const DistanceField& walls = costmap.static_field();
  // Statically passable: the walls' U_rep alone stays under the infeasible threshold along the
  // way, or, from a start already over it, does not rise (PotentialField::path_feasible's rule).
  const auto passable = [&](const Eigen::Vector2d& to) {
    const double length = (to - robot).norm();
    const int steps = std::max(1, static_cast<int>(std::ceil(length / (0.5 * walls.grid().resolution))));
    double previous = field.repulsive_static(walls.distance(robot));
    bool escaping = previous > threshold;
    for (int i = 1; i <= steps; ++i) {
      const double u = field.repulsive_static(walls.distance(robot + (double(i) / steps) * (to - robot)));
      if (u > threshold && (!escaping || u > previous)) return false;
      escaping = escaping && u > threshold;
      previous = u;
    }
    return true;
  };
  WayOutOptions options;
  options.distance = config_.fallback_distance;
  options.directions = config_.fallback_directions;
  options.speed = config_.fallback_speed;
  options.horizon = config_.fallback_horizon;
  options.enough = config_.safety_saturation;
  options.w_hyst = config_.w_hyst;
  const double first = away.norm() > 1e-9 ? std::atan2(away.y(), away.x()) : request.robot_yaw;
  const std::optional<WayOut> out =
      way_out(robot, std::isfinite(first) ? first : 0.0, request.people, passable, request.previous_point, options);
  if (out) {
    choice.outcome = AvoidanceOutcome::kFallbackAwayFromPeople;
    choice.point = out->point;
    choice.path = {robot, choice.point};
    why << ": stepping " << config_.fallback_distance << " m out of the people's way (nearest predicted approach "
        << out->closest_approach << " m)";
    choice.message = why.str();
    return;
  }
  choice.outcome = AvoidanceOutcome::kFallbackStay;
  choice.point = robot;
  choice.path = {robot};
  why << (away.norm() > 1e-9 ? ", every way out of the people's way blocked: staying"
                              : ", no past path and nobody to move away from: staying");
  choice.message = why.str();
}

AvoidanceChoice AvoidancePointSelector::select(const LocalCostmap& costmap, const PotentialField& field,
                                               const AvoidanceRequest& request) const {
  AvoidanceChoice choice;
  if (!request.robot.allFinite()) {
    fall_back(costmap, field, request, choice);
    return choice;
  }
  // Staying: where the robot comes to rest if it brakes now. A walking robot cannot stay where
  // it is, and braking there may carry it into what its band was steering round.
  const Eigen::Vector2d stay =
      request.stopping_point && request.stopping_point->allFinite() ? *request.stopping_point : request.robot;
  if (field.feasible(stay) && (stay == request.robot || field.path_feasible(request.robot, stay)))
    choice.candidates.push_back(score(costmap, field, request, stay, (stay - request.robot).norm()));
  const Eigen::Vector2d goal = field.goal().position;
  if (goal != request.robot && field.feasible(goal) && field.path_feasible(request.robot, goal))
    choice.candidates.push_back(score(costmap, field, request, goal, (goal - request.robot).norm()));
  // The previous x*, while it is still feasible and reachable: without it, a robot that chose to
  // stay while walking found next cycle a new stopping point further on, and chose that. By the
  // corridor's wall, with people passing, it backed away in front of them at 0.6 m/s for 8 s,
  // stopping point after stopping point (corridor_multi, truth perception, bench seed 5).
  if (request.previous_point && request.previous_point->allFinite() && *request.previous_point != stay &&
      *request.previous_point != goal && field.feasible(*request.previous_point) &&
      field.path_feasible(request.robot, *request.previous_point))
    choice.candidates.push_back(
        score(costmap, field, request, *request.previous_point, (*request.previous_point - request.robot).norm()));
  const std::size_t first_sample = choice.candidates.size();
  if (config_.rrt_tree) {
    sample_tree(costmap, field, request, choice);
    // Tree parents index candidates from first_sample on.
    for (std::size_t i = first_sample; i < choice.candidates.size(); ++i)
      if (choice.candidates[i].parent >= 0) choice.candidates[i].parent += static_cast<int>(first_sample);
  } else {
    sample_direct(costmap, field, request, choice);
  }
  // While x_g holds a side step whose side is out of reach, x* stays on x_g's side of the
  // nearest oncoming person's path. Near a person, feasibility flickers with their estimated
  // heading: by the corridor's wall only a handful of samples are feasible, on one side one
  // cycle and on the other the next, and x* swapped sides while x_g held its own. The robot,
  // commanded back and forth, stayed in the middle of the corridor (non_yielding, full
  // perception, seed 20: for 3 s, until the person walked into it). The previous x* is on that
  // side while it is still feasible (a candidate above); in a crowd, other people walk into it.
  const std::optional<HalfPlane>& side = field.goal().held_side;
  const auto on_goal_side = [&](const Eigen::Vector2d& x) { return !side || side->violation(x) <= 0.0; };
  const bool some_on_side = std::any_of(choice.candidates.begin(), choice.candidates.end(),
                                        [&](const AvoidanceCandidate& c) { return on_goal_side(c.position); });
  if (choice.candidates.empty()) {
    fall_back(costmap, field, request, choice);
    return choice;
  }
  // The best on x_g's side if there is one there, else the best of all.
  const auto best = std::max_element(choice.candidates.begin(), choice.candidates.end(), [&](const auto& a, const auto& b) {
    const bool a_in = !some_on_side || on_goal_side(a.position), b_in = !some_on_side || on_goal_side(b.position);
    if (a_in != b_in) return b_in;
    return a.score < b.score;
  });
  choice.best = static_cast<int>(best - choice.candidates.begin());
  choice.outcome = AvoidanceOutcome::kSelected;
  choice.point = best->position;
  // The branch from x* back to the robot, then reversed.
  choice.path.clear();
  for (int i = choice.best; i >= 0; i = choice.candidates[static_cast<size_t>(i)].parent) {
    choice.path.push_back(choice.candidates[static_cast<size_t>(i)].position);
    if (!config_.rrt_tree) break;
  }
  if (choice.path.back() != request.robot) choice.path.push_back(request.robot);
  std::reverse(choice.path.begin(), choice.path.end());
  std::ostringstream why;
  why << "x* = (" << best->position.x() << ", " << best->position.y() << ") with Q = " << best->score << " of "
      << choice.candidates.size() << " feasible candidates (" << choice.rejected_infeasible << " samples infeasible, "
      << choice.rejected_path << " blocked on the way)";
  choice.message = why.str();
  return choice;
}

}  // namespace stepaside::planning
