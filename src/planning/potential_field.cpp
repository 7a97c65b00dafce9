#include "planning/potential_field.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace stepaside::planning {

PotentialField::PotentialField(const PotentialFieldConfig& c) : config_(c) {
  const auto finite_at_least = [](double x, double low) { return std::isfinite(x) && x >= low; };
  if (!finite_at_least(c.alpha, 0.0) || !finite_at_least(c.beta, 0.0) || !finite_at_least(c.beta_static, 0.0) ||
      !finite_at_least(c.d0, 0.0) ||
      c.d0 == 0.0 || !finite_at_least(c.d0_static, 0.0) || c.d0_static == 0.0 || !finite_at_least(c.infeasible_threshold, 0.0) || c.infeasible_threshold == 0.0 ||
      !finite_at_least(c.max_escape, 0.0))
    throw std::invalid_argument(
        "potential field: alpha, beta, beta_static and max_escape must be >= 0, d0, d0_static and "
        "infeasible_threshold > 0");
  const AvoidanceGoalConfig& g = c.goal;
  if (!finite_at_least(g.goal_clearance, 0.0) || !finite_at_least(g.retreat_distance, 0.0) ||
      !finite_at_least(g.blocked_retreat_distance, 0.0) || !finite_at_least(g.min_speed, 0.0) ||
      !finite_at_least(g.side_tie, 0.0) || !finite_at_least(g.min_side_clearance, 0.0) ||
      !finite_at_least(g.max_potential, 0.0) || !finite_at_least(g.path_horizon, 0.0) || g.side_switch_cycles < 0 ||
      g.side_follow_cycles < 1)
    throw std::invalid_argument(
        "potential field: the goal's distances, speed and max_potential must be finite and >= 0, side_switch_cycles >= 0, "
        "side_follow_cycles >= 1");
}

double PotentialField::min_clearance(double beta, double d0) const {
  return beta > 0.0 ? 1.0 / (1.0 / d0 + std::sqrt(2.0 * config_.infeasible_threshold / beta)) : 0.0;
}

double PotentialField::repulsive(double d, double beta, double d0) const {
  if (!(d > 0.0)) return std::numeric_limits<double>::infinity();
  if (d > d0) return 0.0;
  const double k = 1.0 / d - 1.0 / d0;
  return 0.5 * beta * k * k;
}

double PotentialField::attractive(const Eigen::Vector2d& x) const {
  return 0.5 * config_.alpha * (x - goal_.position).squaredNorm();
}

bool PotentialField::cell(const Eigen::Vector2d& p, int& col, int& row) const {
  const Eigen::Vector2d c = (p - origin_) / resolution_;
  if (!(c.x() >= 0.0 && c.y() >= 0.0 && c.x() < width_ && c.y() < height_)) return false;  // NaN too
  col = static_cast<int>(c.x());
  row = static_cast<int>(c.y());
  return true;
}

double PotentialField::value(const Eigen::Vector2d& p) const {
  int c, r;
  return cell(p, c, r) ? at(c, r) : std::numeric_limits<double>::infinity();
}

bool PotentialField::feasible(const Eigen::Vector2d& p) const { return value(p) <= config_.infeasible_threshold; }

bool PotentialField::path_feasible(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
  const double length = (b - a).norm();
  if (!std::isfinite(length)) return false;
  const int steps = std::max(1, static_cast<int>(std::ceil(length / (0.5 * resolution_))));
  const double step_length = length / steps;
  const double threshold = config_.infeasible_threshold;
  double previous = value(a);
  bool escaping = previous > threshold;
  for (int i = 1; i <= steps; ++i) {
    const double u = value(a + (static_cast<double>(i) / steps) * (b - a));
    if (u > threshold) {
      if (!escaping || u > previous || i * step_length > config_.max_escape) return false;
    } else {
      escaping = false;
    }
    previous = u;
  }
  return true;
}

void PotentialField::compute_repulsive(const LocalCostmap& costmap) {
  const OccupancyGrid& grid = costmap.grid();
  width_ = grid.width;
  height_ = grid.height;
  resolution_ = grid.resolution;
  origin_ = grid.origin;
  values_.resize(static_cast<size_t>(width_) * height_);
  // Equation 7 per layer (the header says why), summed.
  const DistanceField& ds = costmap.static_field();
  const DistanceField& dp = costmap.people_field();
  const bool people = !dp.grid().empty();
  for (int r = 0; r < height_; ++r)
    for (int c = 0; c < width_; ++c)
      values_[static_cast<size_t>(r) * width_ + c] = static_cast<float>(
          repulsive_static(ds.at(c, r)) + (people ? repulsive(dp.at(c, r)) : 0.0));
}

void PotentialField::add_attractive() {
  // U_att is separable: 1/2 alpha (dx^2 + dy^2), one term per column and one per row.
  std::vector<float> per_column(static_cast<size_t>(width_));
  for (int c = 0; c < width_; ++c) {
    const double dx = origin_.x() + (c + 0.5) * resolution_ - goal_.position.x();
    per_column[static_cast<size_t>(c)] = static_cast<float>(0.5 * config_.alpha * dx * dx);
  }
  for (int r = 0; r < height_; ++r) {
    const double dy = origin_.y() + (r + 0.5) * resolution_ - goal_.position.y();
    const float row_term = static_cast<float>(0.5 * config_.alpha * dy * dy);
    float* row = values_.data() + static_cast<size_t>(r) * width_;
    for (int c = 0; c < width_; ++c) row[c] += per_column[static_cast<size_t>(c)] + row_term;
  }
}

void PotentialField::compute(const LocalCostmap& costmap, std::span<const prediction::PredictedPerson> people,
                             const std::optional<AvoidanceGoal>& previous_goal,
                             const std::optional<Eigen::Vector2d>& previous_point) {
  compute_repulsive(costmap);
  // values_ holds U_rep alone here, which is what reachability is judged on.
  const Eigen::Vector2d robot = costmap.robot_position();
  const auto reachable = [&](const Eigen::Vector2d& x) {
    return feasible(x) && repulsive_static(costmap.static_field().distance(x)) <= config_.goal.max_potential &&
           path_feasible(robot, x);
  };
  goal_ = place_avoidance_goal(robot, people, config_.goal, reachable, previous_goal, previous_point);
  add_attractive();
}

void PotentialField::compute(const LocalCostmap& costmap, const Eigen::Vector2d& goal) {
  if (!goal.allFinite()) throw std::invalid_argument("potential field: the goal is not finite");
  compute_repulsive(costmap);
  goal_ = {goal, GoalRule::kGiven};
  add_attractive();
}

}  // namespace stepaside::planning
