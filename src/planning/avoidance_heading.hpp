#pragma once
// The heading the robot takes at its avoidance point x*. The robot walks to x* without turning
// round (section IV-C: backward and sideways are free), but beside a wall it squares up with
// it: a body held askew by a wall puts one end of the trunk nearer to the people passing along
// the wall by half the trunk's length times the sine of the angle. By the wall of the 2.2 m
// corridor, where the room to step aside is all there is, the 0.04-0.14 rad a robot carried from
// its start and its side step cost 0.01-0.05 m of the passing person's clearance (non_yielding,
// truth perception, bench seeds 1-20; docs/avoidance.md).
//
// The rule: with a static obstacle within reach of x*, the robot turns its body axis parallel
// to that obstacle's face (perpendicular to the distance field's gradient), whichever way round
// is the smaller turn, when that turn is at most max_turn. Away from walls, or by a face at a
// larger angle (a corner), the heading stays as it is. The wall, not the people passing, sets
// the direction: a person's heading swings as they swerve round the robot, and a robot that
// followed it turned back and forth by 0.3 rad while they passed (corridor_multi, truth
// perception, bench seed 5).

#include <Eigen/Core>

#include "core/occupancy_grid.hpp"

namespace stepaside::planning {

struct AvoidanceHeadingConfig {
  /// Largest turn (rad) that squaring up with a wall may take: the 0.04-0.14 rad above and a
  /// margin. 0 keeps the heading the robot has.
  double max_turn = 0.15;
  /// A wall counts as beside x* within this of it, m: the walls' barrier holds x* 0.229 m from
  /// them (PotentialFieldConfig), and a step aside that stops short still stands beside them.
  double reach = 0.6;

  template <class V>
  void visit(V& v) {
    v("max_turn", max_turn, "largest turn toward parallel with the wall beside the avoidance point, rad (0: keep the heading)");
    v("reach", reach, "a wall within this of the avoidance point is squared up with, m");
  }
};

/// Throws std::invalid_argument unless 0 <= max_turn <= pi/2 and reach > 0 (both finite).
void validate(const AvoidanceHeadingConfig& config);

/// The yaw for x* (map frame, rad): robot_yaw, or the one parallel to the wall beside x* by the
/// rule of the file comment; `walls` is the distance to the static obstacles. A non-finite
/// robot_yaw or x* is returned as robot_yaw.
double avoidance_heading(const Eigen::Vector2d& x, double robot_yaw, const DistanceField& walls,
                         const AvoidanceHeadingConfig& config);

}  // namespace stepaside::planning
