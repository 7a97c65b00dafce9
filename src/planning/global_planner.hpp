#pragma once
// The global planner: a collision-free, clearance-preferring path on the known map from the
// robot to its goal, which the local planner (TimedElasticBand) follows. A* on the inflated map
// (GridAStar), first on blocks of coarse_factor^2 cells and, only if that finds nothing (a
// passage that exists only at full resolution), on the cells; then any-angle shortcutting
// (shortcut_path) on the full-resolution map. When new obstacles appear the
// caller swaps the map (set_map), asks whether the remaining path is still clear
// (first_blocked_segment) and, if not, plans again from the current pose.

#include <Eigen/Core>
#include <optional>
#include <string_view>
#include <vector>

#include "core/occupancy_grid.hpp"
#include "planning/grid_astar.hpp"
#include "planning/inflated_costmap.hpp"

namespace stepaside::planning {

struct GlobalPlannerConfig {
  InflationConfig inflation;
  /// A start or goal closer than robot_radius to an obstacle (a robot pressed against a wall, a
  /// goal on an inflated cell) is moved to the nearest traversable cell within this distance.
  double snap_radius = 0.5;
  /// A* first searches blocks of coarse_factor x coarse_factor cells (2: 0.1 m on a 0.05 m map,
  /// a quarter of the nodes; Nav2's Smac 2D planner downsamples the same way), 1 disables it.
  int coarse_factor = 2;
  bool shortcut = true;

  template <class V>
  void visit(V& v) {
    v("inflation", inflation, "the inflated map the path is searched on");
    v("snap_radius", snap_radius, "how far a blocked start or goal may be moved to free space, m");
    v("coarse_factor", coarse_factor, "cells per side of the blocks A* searches first (1 = cells only)");
    v("shortcut", shortcut, "smooth the grid path by line-of-sight shortcutting");
  }
};

struct GlobalPlan {
  enum class Status {
    kOk,
    kStartOutsideMap,
    kGoalOutsideMap,
    kStartBlocked,  ///< no traversable cell within snap_radius of the start
    kGoalBlocked,   ///< no traversable cell within snap_radius of the goal
    kNoPath,        ///< start and goal are not connected on the inflated map
  };
  Status status = Status::kNoPath;
  /// Map-frame polyline from the start to `goal`; empty unless ok().
  std::vector<Eigen::Vector2d> path;
  /// Where the path ends: the requested goal, or the free cell it was snapped to.
  Eigen::Vector2d goal = Eigen::Vector2d::Zero();
  double length = 0.0;  ///< m
  int expanded = 0;     ///< A* expansions (coarse and fine), for diagnostics
  bool coarse = false;  ///< found by the coarse search

  bool ok() const { return status == Status::kOk; }
};

std::string_view to_string(GlobalPlan::Status status);

class GlobalPlanner {
 public:
  explicit GlobalPlanner(const OccupancyGrid& map, const GlobalPlannerConfig& config = {});

  /// Replaces the known map (for instance with newly seen obstacles marked occupied).
  void set_map(const OccupancyGrid& map);

  /// Plans from `start` to `goal` (map frame). Never throws on an impossible request: the
  /// status says why there is no path. Reuses the search buffers, hence not const.
  GlobalPlan plan(const Eigen::Vector2d& start, const Eigen::Vector2d& goal);

  /// Index k of the first segment path[k]-path[k+1] that the current map blocks (closer than
  /// robot_radius to an obstacle anywhere), or nullopt if the whole path is clear.
  std::optional<std::size_t> first_blocked_segment(const std::vector<Eigen::Vector2d>& path) const;

  const InflatedCostmap& costmap() const { return costmap_; }
  const GlobalPlannerConfig& config() const { return config_; }

 private:
  /// The traversable cell nearest to p within snap_radius, if any.
  std::optional<Eigen::Vector2i> nearest_traversable(const Eigen::Vector2i& cell, const Eigen::Vector2d& p) const;
  /// A traversable coarse block next to `cell` that its centre can reach in a straight line.
  std::optional<Eigen::Vector2i> coarse_entry(const Eigen::Vector2i& cell) const;

  GlobalPlannerConfig config_;
  InflatedCostmap costmap_;
  GridAStar fine_;
  std::optional<GridAStar> coarse_;
};

}  // namespace stepaside::planning
