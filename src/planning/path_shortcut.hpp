#pragma once
// Any-angle smoothing of a grid path: greedy shortcutting with line of sight on the inflated
// map. A shortcut replaces a stretch of the path only if it is clear (robot_radius everywhere
// along it) and costs no more than the stretch under the inflation cost, so cutting a corner
// is taken where it saves distance but not where it would squeeze past a wall the search
// deliberately kept away from.

#include <Eigen/Core>
#include <vector>

#include "planning/inflated_costmap.hpp"

namespace stepaside::planning {

/// The vertices of `path` that remain after shortcutting; the first and last are always kept.
std::vector<Eigen::Vector2d> shortcut_path(const InflatedCostmap& map,
                                           const std::vector<Eigen::Vector2d>& path);

}  // namespace stepaside::planning
