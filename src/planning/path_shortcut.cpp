#include "planning/path_shortcut.hpp"

#include <cmath>

namespace stepaside::planning {
namespace {

// Grid paths are mostly straight runs; dropping their interior vertices first makes the
// shortcut pass linear in the number of turns rather than of cells.
std::vector<Eigen::Vector2d> without_collinear(const std::vector<Eigen::Vector2d>& path) {
  std::vector<Eigen::Vector2d> out;
  for (const Eigen::Vector2d& p : path) {
    if (!out.empty() && p == out.back()) continue;
    if (out.size() >= 2) {
      const Eigen::Vector2d u = out.back() - out[out.size() - 2], v = p - out.back();
      const double cross = u.x() * v.y() - u.y() * v.x();
      if (std::abs(cross) <= 1e-9 * u.norm() * v.norm() && u.dot(v) > 0.0) {
        out.back() = p;
        continue;
      }
    }
    out.push_back(p);
  }
  return out;
}

}  // namespace

std::vector<Eigen::Vector2d> shortcut_path(const InflatedCostmap& map,
                                           const std::vector<Eigen::Vector2d>& path) {
  const std::vector<Eigen::Vector2d> p = without_collinear(path);
  if (p.size() <= 2) return p;
  // Cost along the path up to each vertex. A stretch that is not clear (the robot's own start
  // off a cell centre, say) is charged as hugging a wall all along.
  const double worst = map.multiplier_at(map.config().robot_radius);
  std::vector<double> cost_to(p.size(), 0.0);
  for (size_t k = 1; k < p.size(); ++k) {
    const auto c = map.segment_cost(p[k - 1], p[k]);
    cost_to[k] = cost_to[k - 1] + (c ? *c : worst * (p[k] - p[k - 1]).norm());
  }
  std::vector<Eigen::Vector2d> out{p.front()};
  size_t anchor = 0;
  for (size_t j = 2; j < p.size(); ++j) {
    const auto c = map.segment_cost(p[anchor], p[j]);
    if (c && *c <= cost_to[j] - cost_to[anchor] + 1e-9) continue;
    anchor = j - 1;
    out.push_back(p[anchor]);
  }
  out.push_back(p.back());
  return out;
}

}  // namespace stepaside::planning
