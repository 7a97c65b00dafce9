#include "prediction/along_walls.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace stepaside::prediction {

void validate(const AlongWallsConfig& c) {
  const auto positive = [](double x) { return std::isfinite(x) && x > 0.0; };
  if (!(c.max_angle >= 0.0 && c.max_angle <= M_PI_4))
    throw std::invalid_argument("along_walls: max_angle must be in [0, pi/4] rad");
  if (!positive(c.reach) || !positive(c.lookahead) || !positive(c.tolerance))
    throw std::invalid_argument("along_walls: reach, lookahead and tolerance must be finite and > 0");
  if (!(c.min_speed >= 0.0) || !std::isfinite(c.min_speed) || !(c.min_distance >= 0.0) ||
      !std::isfinite(c.min_distance))
    throw std::invalid_argument("along_walls: min_speed and min_distance must be finite and >= 0");
}

std::vector<PredictedPerson> along_walls(std::span<const PredictedPerson> people, const Eigen::Vector2d& robot,
                                         const DistanceField& walls, const AlongWallsConfig& config) {
  std::vector<PredictedPerson> out(people.begin(), people.end());
  if (config.max_angle <= 0.0) return out;
  // Headings tried: max_angle / kSteps apart on either side of the estimate (1.3 mrad with the
  // defaults, 6.7 mm of lateral offset over lookahead).
  constexpr int kSteps = 60;
  const int samples = std::max(1, static_cast<int>(std::ceil(config.lookahead)));
  for (PredictedPerson& person : out) {
    if (!person.position.allFinite() || !person.velocity.allFinite()) continue;
    const double speed = person.velocity.norm();
    if (speed < config.min_speed || !((person.position - robot).norm() >= config.min_distance)) continue;
    const double here = walls.distance(person.position);
    if (!std::isfinite(here) || here > config.reach) continue;
    const double heading = std::atan2(person.velocity.y(), person.velocity.x());
    double best_change = std::numeric_limits<double>::infinity(), best_heading = heading;
    for (int k = -kSteps; k <= kSteps; ++k) {
      const double h = heading + config.max_angle * k / kSteps;
      const Eigen::Vector2d u(std::cos(h), std::sin(h));
      double change = 0.0;
      for (int i = 1; i <= samples; ++i)
        change += std::abs(walls.distance(person.position + (config.lookahead * i / samples) * u) - here);
      change /= samples;
      // Ties (a heading exactly parallel, and its neighbours within the field's rounding) go to
      // the smaller correction.
      if (change < best_change - 1e-9 || (std::abs(change - best_change) <= 1e-9 &&
                                          std::abs(h - heading) < std::abs(best_heading - heading))) {
        best_change = change;
        best_heading = h;
      }
    }
    if (!(best_change <= config.tolerance)) continue;
    person.velocity = speed * Eigen::Vector2d(std::cos(best_heading), std::sin(best_heading));
  }
  return out;
}

}  // namespace stepaside::prediction
