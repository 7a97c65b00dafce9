#include "planning/potential_field_goal.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace stepaside::planning {

const char* to_string(GoalRule rule) {
  switch (rule) {
    case GoalRule::kNoPeople: return "no oncoming people: goal at the robot";
    case GoalRule::kBeside: return "beside the oncoming path";
    case GoalRule::kMirrorSide: return "beside the oncoming path, on the other side (first side unreachable)";
    case GoalRule::kRetreat: return "retreat along the people's motion (no side reachable)";
    case GoalRule::kUnreachable: return "nothing reachable: goal at the robot";
    case GoalRule::kGiven: return "given by the caller";
  }
  return "unknown";
}

AvoidanceGoal place_avoidance_goal(const Eigen::Vector2d& robot, std::span<const prediction::PredictedPerson> people,
                                   const AvoidanceGoalConfig& config,
                                   const std::function<bool(const Eigen::Vector2d&)>& reachable) {
  // Weighted sums of each person's offset for the three variants: beside, mirror side, retreat.
  std::array<Eigen::Vector2d, 3> sum = {Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
  double weight = 0.0;
  for (const prediction::PredictedPerson& person : people) {
    if (!person.position.allFinite() || !person.velocity.allFinite()) continue;
    const Eigen::Vector2d e = robot - person.position;
    const double distance = e.norm();
    const double speed = person.velocity.norm();
    std::array<Eigen::Vector2d, 3> offset;
    if (speed >= config.min_speed) {
      const Eigen::Vector2d along = person.velocity / speed;
      if (e.dot(along) < 0.0) continue;  // walking away from the robot: not oncoming
      // The person's left, which is the robot's right when it faces them.
      const Eigen::Vector2d left(-along.y(), along.x());
      const double lateral = e.dot(left);
      const double side = std::abs(lateral) < config.side_tie ? 1.0 : (lateral > 0.0 ? 1.0 : -1.0);
      const double gap = std::abs(lateral);
      offset[0] = side * std::max(0.0, config.goal_clearance - gap) * left + config.retreat_distance * along;
      offset[1] = -side * (config.goal_clearance + gap) * left + config.retreat_distance * along;
      offset[2] = config.blocked_retreat_distance * along;
    } else {
      if (distance < 1e-6) continue;  // no direction to push in
      const Eigen::Vector2d away = e / distance;
      offset[0] = offset[1] = std::max(0.0, config.goal_clearance - distance) * away;
      offset[2] = config.blocked_retreat_distance * away;
    }
    const double w = 1.0 / (1.0 + distance);
    for (int i = 0; i < 3; ++i) sum[i] += w * offset[i];
    weight += w;
  }
  if (weight == 0.0) return {robot, GoalRule::kNoPeople};
  constexpr std::array<GoalRule, 3> rules = {GoalRule::kBeside, GoalRule::kMirrorSide, GoalRule::kRetreat};
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector2d goal = robot + sum[i] / weight;
    if (reachable(goal)) return {goal, rules[i]};
  }
  return {robot, GoalRule::kUnreachable};
}

}  // namespace stepaside::planning
