#include "planning/global_planner.hpp"

#include <cmath>
#include <limits>

#include "planning/path_shortcut.hpp"

namespace stepaside::planning {

std::string_view to_string(GlobalPlan::Status status) {
  switch (status) {
    case GlobalPlan::Status::kOk: return "ok";
    case GlobalPlan::Status::kStartOutsideMap: return "start outside the map";
    case GlobalPlan::Status::kGoalOutsideMap: return "goal outside the map";
    case GlobalPlan::Status::kStartBlocked: return "start blocked";
    case GlobalPlan::Status::kGoalBlocked: return "goal blocked";
    case GlobalPlan::Status::kNoPath: return "no path";
  }
  return "unknown";
}

namespace {

std::optional<GridAStar> coarse_search(const InflatedCostmap& costmap, int factor) {
  if (factor <= 1) return std::nullopt;
  return GridAStar(costmap, factor);
}

}  // namespace

GlobalPlanner::GlobalPlanner(const OccupancyGrid& map, const GlobalPlannerConfig& config)
    : config_(config),
      costmap_(map, config.inflation),
      fine_(costmap_, 1),
      coarse_(coarse_search(costmap_, config.coarse_factor)) {}

void GlobalPlanner::set_map(const OccupancyGrid& map) {
  costmap_ = InflatedCostmap(map, config_.inflation);
  fine_ = GridAStar(costmap_, 1);
  coarse_ = coarse_search(costmap_, config_.coarse_factor);
}

std::optional<Eigen::Vector2i> GlobalPlanner::nearest_traversable(const Eigen::Vector2i& cell,
                                                                  const Eigen::Vector2d& p) const {
  if (costmap_.traversable(cell.x(), cell.y())) return cell;
  const OccupancyGrid& grid = costmap_.grid();
  const int reach = static_cast<int>(std::ceil(config_.snap_radius / grid.resolution));
  std::optional<Eigen::Vector2i> best;
  double best_d = config_.snap_radius;
  for (int r = cell.y() - reach; r <= cell.y() + reach; ++r) {
    for (int c = cell.x() - reach; c <= cell.x() + reach; ++c) {
      if (!costmap_.traversable(c, r)) continue;
      const double d = (grid.center_of(c, r) - p).norm();
      if (d <= best_d) {
        best_d = d;
        best = Eigen::Vector2i(c, r);
      }
    }
  }
  return best;
}

std::optional<Eigen::Vector2i> GlobalPlanner::coarse_entry(const Eigen::Vector2i& cell) const {
  const Eigen::Vector2d p = costmap_.grid().center_of(cell.x(), cell.y());
  const Eigen::Vector2i home = coarse_->block_of(cell.x(), cell.y());
  std::optional<Eigen::Vector2i> best;
  double best_d = std::numeric_limits<double>::infinity();
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      const Eigen::Vector2i block = home + Eigen::Vector2i(dx, dy);
      if (!coarse_->traversable(block)) continue;
      const double d = (coarse_->centre(block) - p).norm();
      if (d < best_d && costmap_.segment_cost(p, coarse_->centre(block))) {
        best_d = d;
        best = block;
      }
    }
  }
  return best;
}

GlobalPlan GlobalPlanner::plan(const Eigen::Vector2d& start, const Eigen::Vector2d& goal) {
  GlobalPlan out;
  out.goal = goal;
  const OccupancyGrid& grid = costmap_.grid();
  const auto start_cell = grid.cell_of(start), goal_cell = grid.cell_of(goal);
  if (!start_cell) {
    out.status = GlobalPlan::Status::kStartOutsideMap;
    return out;
  }
  if (!goal_cell) {
    out.status = GlobalPlan::Status::kGoalOutsideMap;
    return out;
  }
  const auto from = nearest_traversable(*start_cell, start);
  if (!from) {
    out.status = GlobalPlan::Status::kStartBlocked;
    return out;
  }
  const auto to = nearest_traversable(*goal_cell, goal);
  if (!to) {
    out.status = GlobalPlan::Status::kGoalBlocked;
    return out;
  }
  if (*to != *goal_cell) out.goal = grid.center_of(to->x(), to->y());

  GridAStar::Result found;
  if (coarse_) {
    const auto a = coarse_entry(*from), b = coarse_entry(*to);
    if (a && b) {
      found = coarse_->search(*a, *b);
      out.coarse = !found.points.empty();
    }
  }
  if (found.points.empty()) {
    const int coarse_expanded = found.expanded;
    found = fine_.search(*from, *to);
    found.expanded += coarse_expanded;
  }
  out.expanded = found.expanded;
  if (found.points.empty()) {
    out.status = GlobalPlan::Status::kNoPath;
    return out;
  }
  // The robot's own position starts the path even when it had to be snapped: getting out of the
  // inflated band is the first thing it must do.
  std::vector<Eigen::Vector2d> raw;
  const auto add = [&](const Eigen::Vector2d& p) {
    if (raw.empty() || p != raw.back()) raw.push_back(p);
  };
  add(start);
  add(grid.center_of(from->x(), from->y()));
  for (const Eigen::Vector2d& p : found.points) add(p);
  add(grid.center_of(to->x(), to->y()));
  add(out.goal);
  out.path = config_.shortcut ? shortcut_path(costmap_, raw) : std::move(raw);
  for (size_t k = 1; k < out.path.size(); ++k) out.length += (out.path[k] - out.path[k - 1]).norm();
  out.status = GlobalPlan::Status::kOk;
  return out;
}

std::optional<std::size_t> GlobalPlanner::first_blocked_segment(
    const std::vector<Eigen::Vector2d>& path) const {
  for (size_t k = 0; k + 1 < path.size(); ++k) {
    if (!costmap_.segment_cost(path[k], path[k + 1])) return k;
  }
  return std::nullopt;
}

}  // namespace stepaside::planning
