#include "planning/avoidance_heading.hpp"

#include <cmath>
#include <stdexcept>

namespace stepaside::planning {

void validate(const AvoidanceHeadingConfig& c) {
  if (!(c.max_turn >= 0.0 && c.max_turn <= M_PI_2))
    throw std::invalid_argument("avoidance heading: max_turn must be in [0, pi/2] rad");
  if (!(c.reach > 0.0) || !std::isfinite(c.reach))
    throw std::invalid_argument("avoidance heading: reach must be finite and > 0");
}

double avoidance_heading(const Eigen::Vector2d& x, double robot_yaw, const DistanceField& walls,
                         const AvoidanceHeadingConfig& config) {
  if (!std::isfinite(robot_yaw) || !x.allFinite() || walls.grid().empty()) return robot_yaw;
  const double d = walls.distance(x);
  if (!(d <= config.reach)) return robot_yaw;
  const Eigen::Vector2d normal = walls.gradient(x);
  if (!normal.allFinite() || normal.norm() < 1e-6) return robot_yaw;
  // Parallel to the face either way round: the turn to the face's direction, folded into
  // [-pi/2, pi/2].
  const double face = std::atan2(normal.x(), -normal.y());  // the normal turned by 90 degrees
  double turn = std::remainder(face - robot_yaw, 2.0 * M_PI);
  if (turn > M_PI_2) turn -= M_PI;
  if (turn < -M_PI_2) turn += M_PI;
  if (std::abs(turn) > config.max_turn) return robot_yaw;
  return robot_yaw + turn;
}

}  // namespace stepaside::planning
