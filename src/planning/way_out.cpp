#include "planning/way_out.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/segment.hpp"

namespace stepaside::planning {

double closest_approach(const Eigen::Vector2d& from, const Eigen::Vector2d& to, double speed,
                        std::span<const prediction::PredictedPerson> people, double horizon) {
  const double length = (to - from).norm();
  const double walk_time = length / speed;
  const double arrive = std::min(walk_time, horizon);
  const Eigen::Vector2d walk = length > 0.0 ? Eigen::Vector2d(speed * (to - from) / length) : Eigen::Vector2d::Zero();
  double nearest = std::numeric_limits<double>::infinity();
  const Eigen::Vector2d zero = Eigen::Vector2d::Zero();
  for (const prediction::PredictedPerson& person : people) {
    // Robot minus person is linear in t: from - p + (walk - v) t while walking, to - p - v t
    // once there (if within the horizon); the nearest of each piece is that segment's distance
    // from the origin.
    const Eigen::Vector2d start = from - person.position;
    const Eigen::Vector2d there = start + arrive * (walk - person.velocity);
    nearest = std::min(nearest, distance_to_segment(zero, start, there));
    if (walk_time < horizon)
      nearest = std::min(nearest, distance_to_segment(zero, there, to - person.position - horizon * person.velocity));
  }
  return nearest;
}

std::optional<WayOut> way_out(const Eigen::Vector2d& robot, double first_direction,
                              std::span<const prediction::PredictedPerson> people,
                              const std::function<bool(const Eigen::Vector2d&)>& passable,
                              const std::optional<Eigen::Vector2d>& previous, const WayOutOptions& options) {
  std::vector<prediction::PredictedPerson> known;
  for (const prediction::PredictedPerson& p : people)
    if (p.position.allFinite() && p.velocity.allFinite()) known.push_back(p);
  if (known.empty()) return std::nullopt;
  std::optional<WayOut> best;
  double best_score = -std::numeric_limits<double>::infinity();
  const int n = options.directions;
  for (int k = 0; k < n; ++k) {
    const int step = (k + 1) / 2 * (k % 2 == 1 ? -1 : 1);  // 0, -1, +1, -2, +2, ...
    const double angle = first_direction + 2.0 * M_PI * step / n;
    const Eigen::Vector2d to = robot + options.distance * Eigen::Vector2d(std::cos(angle), std::sin(angle));
    if (!to.allFinite() || !passable(to)) continue;
    const double approach = closest_approach(robot, to, options.speed, known, options.horizon);
    const double score = std::min(approach, options.enough) -
                         options.w_hyst * (previous && previous->allFinite() ? (to - *previous).norm() : 0.0);
    if (score > best_score + 1e-9) {
      best = WayOut{to, approach};
      best_score = score;
    }
  }
  return best;
}

}  // namespace stepaside::planning
