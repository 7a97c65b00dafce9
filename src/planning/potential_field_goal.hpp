#pragma once
// Where the attractive term of the potential field pulls (x_g of equation 6) during a conflict
// warning. The paper sets "the goal point based on the predicted dynamic objects"; the rule here
// (docs/avoidance.md has the reasoning):
//
// For each oncoming person (moving faster than min_speed, and the robot ahead of them rather
// than behind), the robot's offset from the person's path line is split into a lateral part
// (across the path) and an along part. The person's goal offset is
//   - beside: a lateral shift that brings the robot goal_clearance from the path line, to the
//     side it is already on (the robot's own right when it is within side_tie of the line, the
//     keep-right convention, so a person who also keeps right moves away from it), plus
//   - behind: retreat_distance further along the person's direction of motion.
// A standing or slow person pushes straight away from themselves to goal_clearance.
// People are weighted by 1 / (1 + distance) and their offsets averaged, so the nearest dominates.
//
// The goal must be reachable: inside the map, feasible and where the static obstacles' U_rep is at
// most max_potential, with a clear straight path (a callback decides). If the goal beside is not,
// the mirror side is tried (a wall on one side). If neither is, the side step is shortened to the
// farthest reachable one on either side (in a corridor: to the wall, the paper's Fig. 6, where the
// person passes the robot) as long as it still takes the robot min_side_clearance from the nearest
// oncoming person's path line, from the stretch every other one walks in the next path_horizon, and
// from every standing person (on its own side the robot may also stay as far out as it is, or come
// back in a little); the side with more room wins. The side sticks: given the previous cycle's
// goal, the side nearer it is tried first (full, then shortened), so that a robot near a person's
// path line, or between two sides of equal room, does not flip its step from one cycle to the next;
// and a side step keeps the previous goal's place along the people's motion (recomputed from the
// robot each cycle, the step back would recede as the robot walks to it), unless that place is out
// of reach, when the same side is tried again straight out from where the robot stands; a side
// out of reach is given up only after side_switch_cycles cycles in a row (the previous goal is
// kept until then), as its reach flickers with the person's estimated heading; and the side
// follows the avoidance point x* chosen for the previous goal once x* has lain across the
// nearest oncoming person's path line for side_follow_cycles cycles in a row. Only when
// no side has that much room (a corridor too narrow to step aside) does the goal become a pure
// retreat of blocked_retreat_distance along the people's mean direction, and if nothing is
// reachable the robot's own position, so that the repulsive field alone shapes the choice.

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <span>

#include "planning/half_plane.hpp"
#include "prediction/predicted_person.hpp"

namespace stepaside::planning {

struct AvoidanceGoalConfig {
  /// Distance from a person's path line the goal keeps: the conflict safety radius (1.2 m)
  /// plus a margin for the person's drift.
  double goal_clearance = 1.5;
  /// How far the goal also steps back along the person's direction (moving away as they come).
  double retreat_distance = 0.5;
  /// The retreat when no side step is reachable, placed anew each cycle so that the robot keeps
  /// backing away as the people come: 2.5 s at the Go1's 0.8 m/s backward limit.
  double blocked_retreat_distance = 2.0;
  /// People slower than this have no oncoming path; they push straight away.
  double min_speed = 0.2;
  /// Within this of a person's path line the robot counts as on it and steps to its right.
  double side_tie = 0.1;
  /// A shortened side step counts only if it takes the robot (centre) this far from every
  /// oncoming person's path line: the Go1's 0.15 m half width side-on, a 0.25 m person and
  /// 0.2 m, which people passing in a corridor accept (and they swerve a little, which the
  /// 0.5 m personal space then asks of them). Less room than this: retreat instead.
  double min_side_clearance = 0.6;
  /// How much of an oncoming person's path min_side_clearance is measured against, except for
  /// the nearest person's, which counts whole: the stretch they walk in this time, the local
  /// costmap's sweep_time. Against the whole line, a second person 9 m away whose heading was
  /// off by a degree ruled out the side step at the wall that the first one left room for, and
  /// the robot backed down the corridor ahead of them instead.
  double path_horizon = 5.0;
  /// The goal must lie where the static obstacles' U_rep is at most this, out of the steep band
  /// in front of a wall (it rises to the infeasible threshold within 0.015 m there): a goal in
  /// that band would pull the avoidance point to a place that equation 8 then scores badly.
  double max_potential = 5.0;
  /// Control cycles in a row that the previous goal's side must be out of reach before the
  /// encounter gives it up (for the other side or a retreat); until then the previous goal is
  /// kept. By the wall of the 2.2 m corridor a side step clears the nearest person's line by
  /// only 0.7-0.8 m, measured up to 9 m ahead of them, and a degree of heading noise moves
  /// that by 0.15 m: with full perception the side flipped from one cycle to the next, 73 times
  /// in 19 of 20 corridor_single runs (bench seeds 1-20; 31 with the hold). 5: half a second
  /// at 10 Hz.
  int side_switch_cycles = 5;
  /// Control cycles in a row that the avoidance point x* chosen for a side step must lie on
  /// the other side of the nearest oncoming person's path line (by more than side_tie) before
  /// the side step follows it there. Equation 8 weighs every feasible place, and when a person
  /// drifts toward the robot's side x* crosses over first: with x_g left behind, the robot was
  /// commanded to one side and then back to the other. In corridor_overtaking (full perception,
  /// bench seed 20) x* went right while x_g held the left, came back with x_g, and went right
  /// again; the robot stayed within 0.05 m of the centre line for 1.6 s after x* first went
  /// over (8.6-10.2 s), and the person passed it at 0.34 m. 2: one cycle of x* across may be a
  /// flicker of feasibility.
  int side_follow_cycles = 2;

  template <class V>
  void visit(V& v) {
    v("goal_clearance", goal_clearance, "distance from a person's predicted path the goal keeps, m");
    v("retreat_distance", retreat_distance, "extra step back along the person's motion, m");
    v("blocked_retreat_distance", blocked_retreat_distance,
      "retreat along the people's motion when no side step is reachable, m");
    v("min_speed", min_speed, "people slower than this push straight away instead, m/s");
    v("side_tie", side_tie, "within this of a person's path the robot steps to its own right, m");
    v("min_side_clearance", min_side_clearance,
      "a side step shortened to the room there is must still reach this far from every oncoming path, m");
    v("path_horizon", path_horizon,
      "min_side_clearance counts the stretch of path a person walks in this time (the nearest person's whole path), s");
    v("max_potential", max_potential, "the goal lies where the static obstacles' U_rep is at most this");
    v("side_switch_cycles", side_switch_cycles,
      "cycles in a row the previous side step must be out of reach before the encounter gives up its side");
    v("side_follow_cycles", side_follow_cycles,
      "cycles in a row the avoidance point must lie across the nearest oncoming path before the side step follows it");
  }
};

enum class GoalRule {
  kNoPeople,     ///< nobody oncoming or near: x_g at the robot
  kBeside,       ///< the side step (and step back) of the rule
  kMirrorSide,   ///< the other side: the first unreachable, or kept from the previous goal
  kSideAsRoomAllows,  ///< neither full side step reachable: the longest reachable one
  kRetreat,      ///< no side reachable: straight back along the people's motion
  kUnreachable,  ///< nothing reachable: x_g at the robot
  kGiven,        ///< given by the caller (a navigation target, a fallback point)
};
const char* to_string(GoalRule rule);

struct AvoidanceGoal {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  ///< x_g, m, map frame
  GoalRule rule = GoalRule::kNoPeople;
  /// Cycles in a row this side step has been kept although its side was out of reach
  /// (AvoidanceGoalConfig::side_switch_cycles).
  int held_cycles = 0;
  /// While held: the side of the nearest oncoming person's path line that x_g lies on (none
  /// without an oncoming person). The avoidance point selector keeps x* there.
  std::optional<HalfPlane> held_side = std::nullopt;
  /// Cycles in a row the avoidance point x* chosen for this side step lay on the other side of
  /// the nearest oncoming person's path line (AvoidanceGoalConfig::side_follow_cycles).
  int other_side_cycles = 0;
};

/// Places x_g by the rule of the file comment. `reachable(x)` says whether the robot can go
/// straight from robot to x; `previous` is the last cycle's goal of the same encounter, if any
/// (a side step keeps its side and its place along the motion; a retreat or no goal keeps
/// nothing); `previous_point` is the avoidance point x* chosen last cycle for `previous`, whose
/// side the side step follows after side_follow_cycles.
/// People that are not finite are ignored.
AvoidanceGoal place_avoidance_goal(const Eigen::Vector2d& robot, std::span<const prediction::PredictedPerson> people,
                                   const AvoidanceGoalConfig& config,
                                   const std::function<bool(const Eigen::Vector2d&)>& reachable,
                                   const std::optional<AvoidanceGoal>& previous = std::nullopt,
                                   const std::optional<Eigen::Vector2d>& previous_point = std::nullopt);

/// What to pass as `previous` in the next cycle of the same encounter: the goal just placed,
/// unless nothing was reachable. A goal at the robot has no side and no place of its own, and
/// forgetting the last side step's place would set the next one back by retreat_distance, so
/// that the robot crept down a corridor one unreachable cycle at a time.
std::optional<AvoidanceGoal> previous_for_next_cycle(const std::optional<AvoidanceGoal>& previous,
                                                     const AvoidanceGoal& placed);

}  // namespace stepaside::planning
