#pragma once
// A half-plane of the ground plane (or of velocity space): the points x with
// normal . (x - point) >= 0, normal of unit length. ORCA's velocity constraints and the side of a
// person's path that an avoidance goal holds.

#include <Eigen/Core>

namespace stepaside::planning {

struct HalfPlane {
  Eigen::Vector2d point = Eigen::Vector2d::Zero();
  Eigen::Vector2d normal = Eigen::Vector2d::UnitX();

  /// How far x lies outside (> 0) or inside (< 0).
  double violation(const Eigen::Vector2d& x) const { return normal.dot(point - x); }
};

}  // namespace stepaside::planning
