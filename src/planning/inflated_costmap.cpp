#include "planning/inflated_costmap.hpp"

#include <algorithm>
#include <cmath>

namespace stepaside::planning {
namespace {

// Stands in for +infinity (an all-free map) so that bilinear weights of 0 stay 0, not NaN.
constexpr double kFar = 1e6;

OccupancyGrid obstacles_of(const OccupancyGrid& map, bool unknown_is_free) {
  OccupancyGrid obstacles = map;
  for (auto& c : obstacles.cells) {
    if (c == OccupancyGrid::kUnknown) c = unknown_is_free ? OccupancyGrid::kFree : OccupancyGrid::kOccupied;
  }
  return obstacles;
}

}  // namespace

InflatedCostmap::InflatedCostmap(const OccupancyGrid& map, const InflationConfig& config)
    : config_(config), field_(obstacles_of(map, config.unknown_is_free)) {
  multiplier_.resize(map.cells.size());
  for (int r = 0; r < map.height; ++r) {
    for (int c = 0; c < map.width; ++c) {
      const double d = field_.at(c, r);
      multiplier_[static_cast<size_t>(index(c, r))] =
          d < config_.robot_radius ? kBlocked : static_cast<float>(multiplier_at(d));
    }
  }
}

double InflatedCostmap::multiplier_at(double d) const {
  if (d >= config_.inflation_radius) return 1.0;
  return 1.0 + config_.clearance_weight *
                   std::exp(-config_.cost_scaling_factor * std::max(0.0, d - config_.robot_radius));
}

template <class Piece>
bool InflatedCostmap::walk(const Eigen::Vector2d& a, const Eigen::Vector2d& b, Piece&& piece) const {
  const OccupancyGrid& g = grid();
  const int w = g.width, h = g.height;
  if (w < 2 || h < 2) return false;
  // Dual-grid coordinates: cell centres sit on integers, so dual cell (i, j) spans centres
  // (i..i+1, j..j+1) and distance() is bilinear inside it.
  const Eigen::Vector2d half(0.5, 0.5);
  const Eigen::Vector2d ua = (a - g.origin) / g.resolution - half;
  const Eigen::Vector2d ub = (b - g.origin) / g.resolution - half;
  const auto inside = [&](const Eigen::Vector2d& u) {
    return u.x() >= 0.0 && u.y() >= 0.0 && u.x() <= w - 1 && u.y() <= h - 1;
  };
  if (!inside(ua) || !inside(ub)) return false;  // the span of centres is convex

  const Eigen::Vector2d du = ub - ua;
  const double length = (b - a).norm();
  int cx = std::min(static_cast<int>(ua.x()), w - 2);
  int cy = std::min(static_cast<int>(ua.y()), h - 2);
  // Amanatides-Woo traversal: parameter t in [0, 1] at which the next x / y dual line is crossed.
  constexpr double kNever = std::numeric_limits<double>::infinity();
  const int step_x = du.x() > 0 ? 1 : -1, step_y = du.y() > 0 ? 1 : -1;
  const double dt_x = du.x() != 0 ? 1.0 / std::abs(du.x()) : kNever;
  const double dt_y = du.y() != 0 ? 1.0 / std::abs(du.y()) : kNever;
  double next_x = du.x() > 0 ? (cx + 1 - ua.x()) * dt_x : du.x() < 0 ? (ua.x() - cx) * dt_x : kNever;
  double next_y = du.y() > 0 ? (cy + 1 - ua.y()) * dt_y : du.y() < 0 ? (ua.y() - cy) * dt_y : kNever;

  const auto clearance = [&](int c, int r) { return std::min(static_cast<double>(field_.at(c, r)), kFar); };
  double t = 0.0;
  while (true) {
    const double t_end = std::min({1.0, next_x, next_y});
    const double d00 = clearance(cx, cy), d10 = clearance(cx + 1, cy);
    const double d01 = clearance(cx, cy + 1), d11 = clearance(cx + 1, cy + 1);
    const auto at = [&](double s) {
      const Eigen::Vector2d u = ua + s * du;
      const double fx = std::clamp(u.x() - cx, 0.0, 1.0), fy = std::clamp(u.y() - cy, 0.0, 1.0);
      return (1 - fx) * (1 - fy) * d00 + fx * (1 - fy) * d10 + (1 - fx) * fy * d01 + fx * fy * d11;
    };
    // Along a line the bilinear interpolant is a quadratic: its minimum on the piece is at an end
    // or at its vertex.
    const double f0 = at(t), f1 = at(t_end), fm = at(0.5 * (t + t_end));
    const double c2 = 2.0 * (f0 + f1 - 2.0 * fm), c1 = 4.0 * fm - 3.0 * f0 - f1;
    double lowest = std::min(f0, f1);
    if (c2 > 0.0) {
      const double s = -c1 / (2.0 * c2);
      if (s > 0.0 && s < 1.0) lowest = std::min(lowest, f0 + c1 * s + c2 * s * s);
    }
    if (!piece(lowest, fm, length * (t_end - t))) return false;
    if (t_end >= 1.0) return true;
    t = t_end;
    if (next_x < next_y) {
      cx = std::clamp(cx + step_x, 0, w - 2);
      next_x += dt_x;
    } else {
      cy = std::clamp(cy + step_y, 0, h - 2);
      next_y += dt_y;
    }
  }
}

std::optional<double> InflatedCostmap::segment_cost(const Eigen::Vector2d& a,
                                                    const Eigen::Vector2d& b) const {
  double cost = 0.0;
  const bool clear = walk(a, b, [&](double min_d, double mid_d, double length) {
    if (min_d < config_.robot_radius) return false;
    cost += length * multiplier_at(mid_d);
    return true;
  });
  if (!clear) return std::nullopt;
  return cost;
}

}  // namespace stepaside::planning
