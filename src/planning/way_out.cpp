#include "planning/way_out.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace stepaside::planning {
namespace {

// min |a + b t| over t in [t0, t1].
double closest_on_interval(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double t0, double t1) {
  const double bb = b.squaredNorm();
  const double t = bb > 0.0 ? std::clamp(-a.dot(b) / bb, t0, t1) : t0;
  return (a + t * b).norm();
}

}  // namespace

double closest_approach(const Eigen::Vector2d& from, const Eigen::Vector2d& to, double speed,
                        std::span<const prediction::PredictedPerson> people, double horizon) {
  const double length = (to - from).norm();
  const double arrive = std::min(length / speed, horizon);
  const Eigen::Vector2d walk = length > 0.0 ? Eigen::Vector2d(speed * (to - from) / length) : Eigen::Vector2d::Zero();
  double nearest = std::numeric_limits<double>::infinity();
  for (const prediction::PredictedPerson& person : people) {
    // Robot minus person: from - p + (walk - v) t while walking, to - p - v t once there.
    nearest = std::min(nearest, closest_on_interval(from - person.position, walk - person.velocity, 0.0, arrive));
    nearest = std::min(nearest, closest_on_interval(to - person.position, -person.velocity, arrive, horizon));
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
