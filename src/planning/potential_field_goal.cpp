#include "planning/potential_field_goal.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

namespace stepaside::planning {

const char* to_string(GoalRule rule) {
  switch (rule) {
    case GoalRule::kNoPeople: return "no oncoming people: goal at the robot";
    case GoalRule::kBeside: return "beside the oncoming path";
    case GoalRule::kMirrorSide: return "beside the oncoming path, on the other side (first side unreachable)";
    case GoalRule::kSideAsRoomAllows: return "beside the oncoming path as far as the room allows (no full side step)";
    case GoalRule::kRetreat: return "retreat along the people's motion (no side reachable)";
    case GoalRule::kUnreachable: return "nothing reachable: goal at the robot";
    case GoalRule::kGiven: return "given by the caller";
  }
  return "unknown";
}

namespace {

// How a person sees a goal: its distance from the path they walk from `from` along the unit
// `along` (zero for a standing person), for `length` (the whole ray when `ray`).
struct PathAhead {
  Eigen::Vector2d from, along;
  double length = 0.0;
  bool ray = false;
  double distance = 0.0;  ///< of the person from the robot
  double gap(const Eigen::Vector2d& x) const {
    const double u = std::max(0.0, (x - from).dot(along));
    return (x - (from + (ray ? u : std::min(u, length)) * along)).norm();
  }
};

}  // namespace

AvoidanceGoal place_avoidance_goal(const Eigen::Vector2d& robot, std::span<const prediction::PredictedPerson> people,
                                   const AvoidanceGoalConfig& config,
                                   const std::function<bool(const Eigen::Vector2d&)>& reachable,
                                   const std::optional<AvoidanceGoal>& previous,
                                   const std::optional<Eigen::Vector2d>& previous_point) {
  // Weighted sums of each person's offset, split into the part across their path (which a
  // shortened side step scales) and the part along it, for the three variants: beside, mirror
  // side, retreat.
  std::array<Eigen::Vector2d, 3> lateral_sum, along_sum;
  lateral_sum.fill(Eigen::Vector2d::Zero());
  along_sum.fill(Eigen::Vector2d::Zero());
  std::vector<PathAhead> paths;
  Eigen::Vector2d direction_sum = Eigen::Vector2d::Zero();  // of the oncoming people's motion
  double weight = 0.0;
  for (const prediction::PredictedPerson& person : people) {
    if (!person.position.allFinite() || !person.velocity.allFinite()) continue;
    const Eigen::Vector2d e = robot - person.position;
    const double distance = e.norm();
    const double speed = person.velocity.norm();
    std::array<Eigen::Vector2d, 3> lateral, along_part;
    if (speed >= config.min_speed) {
      const Eigen::Vector2d along = person.velocity / speed;
      if (e.dot(along) < 0.0) continue;  // walking away from the robot: not oncoming
      // The person's left, which is the robot's right when it faces them.
      const Eigen::Vector2d left(-along.y(), along.x());
      const double offset = e.dot(left);
      const double side = std::abs(offset) < config.side_tie ? 1.0 : (offset > 0.0 ? 1.0 : -1.0);
      const double gap = std::abs(offset);
      lateral = {side * std::max(0.0, config.goal_clearance - gap) * left,
                 -side * (config.goal_clearance + gap) * left, Eigen::Vector2d::Zero()};
      along_part = {config.retreat_distance * along, config.retreat_distance * along,
                    config.blocked_retreat_distance * along};
      paths.push_back({person.position, along, config.path_horizon * speed, false, distance});
      direction_sum += along / (1.0 + distance);
    } else {
      if (distance < 1e-6) continue;  // no direction to push in
      const Eigen::Vector2d away = e / distance;
      lateral[0] = lateral[1] = std::max(0.0, config.goal_clearance - distance) * away;
      lateral[2] = Eigen::Vector2d::Zero();
      along_part = {Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), config.blocked_retreat_distance * away};
      paths.push_back({person.position, Eigen::Vector2d::Zero(), 0.0, false, distance});
    }
    const double w = 1.0 / (1.0 + distance);
    for (int i = 0; i < 3; ++i) {
      lateral_sum[i] += w * lateral[i];
      along_sum[i] += w * along_part[i];
    }
    weight += w;
  }
  if (weight == 0.0) return {robot, GoalRule::kNoPeople};
  // The nearest oncoming person's heading is known best and they pass first: their whole path
  // counts, so that a corridor too narrow to let them by is retreated from while they are
  // still further away than their swept footprint reaches (after that the robot stands in it).
  PathAhead* nearest = nullptr;
  for (PathAhead& path : paths)
    if (path.along != Eigen::Vector2d::Zero() && (!nearest || path.distance < nearest->distance)) nearest = &path;
  if (nearest) nearest->ray = true;
  // A side step keeps the previous goal's place along the people's motion: recomputed from the
  // robot each cycle, the step back would recede as the robot walks to it, and the robot would
  // back away in front of the people instead of letting them pass.
  const Eigen::Vector2d direction = direction_sum.norm() > 1e-9 ? direction_sum.normalized() : Eigen::Vector2d::Zero();
  // Only a side step anchors: a retreat's place would pull the next side step back with it.
  const bool anchored = previous && previous->position.allFinite() &&
                        (previous->rule == GoalRule::kBeside || previous->rule == GoalRule::kMirrorSide ||
                         previous->rule == GoalRule::kSideAsRoomAllows);
  const Eigen::Vector2d anchor = anchored ? previous->position : Eigen::Vector2d::Zero();
  // A side step at the anchor's place along the motion (keep_place), or placed from the robot:
  // without an anchor with the step back, with one straight out from where the robot stands (a
  // step back from the robot each time the kept place was out of reach walked the robot down
  // the corridor's wall in front of the people: corridor_multi, full perception, seed 12).
  const auto goal_of = [&](int variant, double scale, bool keep_place) -> Eigen::Vector2d {
    const Eigen::Vector2d lateral = robot + scale * lateral_sum[variant] / weight;
    if (variant == 2 || !anchored) return lateral + along_sum[variant] / weight;
    if (!keep_place) return lateral;
    return lateral + (anchor - lateral).dot(direction) * direction;
  };
  // The nearest oncoming person's left, and a point's offset toward it from their path line.
  const Eigen::Vector2d nearest_left =
      nearest ? Eigen::Vector2d(-nearest->along.y(), nearest->along.x()) : Eigen::Vector2d::Zero();
  const auto offset_from_nearest = [&](const Eigen::Vector2d& x) {
    return nearest ? (x - nearest->from).dot(nearest_left) : 0.0;
  };
  // Last cycle's x* across the nearest person's path line from the previous goal: after
  // side_follow_cycles such cycles in a row, the side step follows it.
  int other_side_cycles = 0;
  if (anchored && nearest && previous_point && previous_point->allFinite()) {
    const double point_offset = offset_from_nearest(*previous_point);
    if (offset_from_nearest(anchor) * point_offset < 0.0 && std::abs(point_offset) > config.side_tie)
      other_side_cycles = previous->other_side_cycles + 1;
  }
  const bool follow_point = other_side_cycles >= config.side_follow_cycles;
  // The count goes on while the goal stays on the anchor's side.
  const auto counted = [&](AvoidanceGoal goal) {
    if (!follow_point && offset_from_nearest(goal.position) * offset_from_nearest(anchor) > 0.0)
      goal.other_side_cycles = other_side_cycles;
    return goal;
  };
  // The side tried first: the one the robot is on, or the one of the previous goal (of x*
  // when the side step follows it).
  const Eigen::Vector2d side_of = follow_point ? *previous_point : anchor;
  int first = 0;
  if (anchored && (goal_of(1, 1.0, true) - side_of).squaredNorm() < (goal_of(0, 1.0, true) - side_of).squaredNorm())
    first = 1;
  const auto rule_of = [](int variant) { return variant == 0 ? GoalRule::kBeside : GoalRule::kMirrorSide; };
  // The longest reachable shortened side step on one side, if it clears every person's path
  // ahead by min_side_clearance, with that gap.
  const auto least_gap = [&](const Eigen::Vector2d& x) {
    double gap = std::numeric_limits<double>::infinity();
    for (const PathAhead& path : paths) gap = std::min(gap, path.gap(x));
    return gap;
  };
  struct Shortened {
    Eigen::Vector2d goal;
    double gap;
  };
  const auto shortened = [&](int variant, bool keep_place) -> std::optional<Shortened> {
    constexpr int kScaleSteps = 40;
    // On its own side (variant 0) the robot may also keep its lateral place or give some back
    // (scale <= 0) when it already stands further out than the wall's barrier allows a goal.
    const int lowest = variant == 0 ? -kScaleSteps / 2 : 1;
    for (int k = kScaleSteps - 1; k >= lowest; --k) {
      const Eigen::Vector2d goal = goal_of(variant, static_cast<double>(k) / kScaleSteps, keep_place);
      const double gap = least_gap(goal);
      if (gap < config.min_side_clearance) break;  // shorter steps on this side only come closer to the paths
      if (reachable(goal)) return Shortened{goal, gap};
    }
    return std::nullopt;
  };
  if (anchored) {
    // One encounter, one side: the previous goal's side, full and then shortened, before the
    // other side. Trying both full steps first flipped the side whenever the robot stood near
    // a person's path line, where the full step on its side was reachable one cycle and not the
    // next (the way out of the swept footprint just within max_escape), and the robot dithered
    // between the two sides instead of stepping out. On each side the kept place first, then
    // the place from the robot: a robot still inside a footprint's infeasible band may only
    // leave it straight out (max_escape), and the kept place can lie too far back for that.
    for (const int variant : {first, 1 - first}) {
      for (const bool keep_place : {true, false}) {
        if (const Eigen::Vector2d goal = goal_of(variant, 1.0, keep_place); reachable(goal))
          return counted({goal, rule_of(variant)});
        if (const std::optional<Shortened> step = shortened(variant, keep_place))
          return counted({step->goal, GoalRule::kSideAsRoomAllows});
      }
      // The encounter's side is out of reach: keep its goal for a few cycles before giving it
      // up, since its reach flickers with the person's estimated heading (unless the side was
      // x*'s, which the previous goal is not on).
      if (variant == first && !follow_point && previous->held_cycles + 1 < config.side_switch_cycles) {
        AvoidanceGoal held{previous->position, previous->rule, previous->held_cycles + 1};
        held.other_side_cycles = other_side_cycles;
        if (const double offset = offset_from_nearest(held.position); nearest && std::abs(offset) > 1e-6)
          held.held_side = HalfPlane{nearest->from, offset > 0.0 ? nearest_left : Eigen::Vector2d(-nearest_left)};
        return held;
      }
    }
  } else {
    for (const int variant : {first, 1 - first})
      if (const Eigen::Vector2d goal = goal_of(variant, 1.0, false); reachable(goal)) return {goal, rule_of(variant)};
    // Neither full step: the side with the wider gap wins (the robot's own side on a tie).
    std::optional<Shortened> best = shortened(first, false);
    if (const std::optional<Shortened> other = shortened(1 - first, false); other && (!best || other->gap > best->gap))
      best = other;
    if (best) return {best->goal, GoalRule::kSideAsRoomAllows};
  }
  if (const Eigen::Vector2d goal = goal_of(2, 1.0, false); reachable(goal)) return {goal, GoalRule::kRetreat};
  return {robot, GoalRule::kUnreachable};
}

std::optional<AvoidanceGoal> previous_for_next_cycle(const std::optional<AvoidanceGoal>& previous,
                                                     const AvoidanceGoal& placed) {
  return placed.rule == GoalRule::kUnreachable ? previous : std::optional<AvoidanceGoal>(placed);
}

}  // namespace stepaside::planning
