#pragma once
// The known map as the global planner sees it: inflated by the robot radius (a cell is
// traversable when its centre is at least robot_radius from every obstacle, so the robot can be
// treated as a point), with a Nav2-like inflation cost that decays with clearance so that paths
// keep away from walls when there is room.
//
// Cost of moving a distance ds through a cell at clearance d (metres):
//   ds * (1 + clearance_weight * exp(-cost_scaling_factor * (d - robot_radius)))  d in [r, inflation_radius)
//   ds                                                                            d >= inflation_radius
//   blocked                                                                       d <  robot_radius
// The unit multiplier away from obstacles keeps the straight-line distance an admissible A*
// heuristic.

#include <Eigen/Core>
#include <limits>
#include <optional>
#include <vector>

#include "core/occupancy_grid.hpp"

namespace stepaside::planning {

struct InflationConfig {
  /// Circumscribed radius of the Go1 trunk (0.65 m x 0.30 m: hypot(0.325, 0.15) = 0.358 m), so
  /// a traversable cell is collision free at any heading.
  double robot_radius = 0.36;
  /// Nav2 uses 0.55 m for robots of about 0.2 m radius; a Go1 is larger, so the preference for
  /// clearance reaches further out (a 2.2 m corridor is still cost free on its centre line).
  double inflation_radius = 1.0;
  /// Nav2's default is 10 /m over its 0.33 m band; 5 /m spreads the decay over our 0.64 m band.
  double cost_scaling_factor = 5.0;
  /// Extra cost per metre right at the robot radius (Nav2's 252 on a 0-253 scale, relative to a
  /// neutral step cost, is near-lethal; here a path may trade 1 m of detour for 2 m of hugging).
  double clearance_weight = 2.0;
  /// Unknown cells (map_server's -1) are free when true, obstacles otherwise.
  bool unknown_is_free = false;

  template <class V>
  void visit(V& v) {
    v("robot_radius", robot_radius, "robot circumscribed radius: minimum clearance of a path, m");
    v("inflation_radius", inflation_radius, "clearance beyond which the map costs nothing extra, m");
    v("cost_scaling_factor", cost_scaling_factor, "decay rate of the inflation cost, 1/m");
    v("clearance_weight", clearance_weight, "extra cost factor at the robot radius (1 = double cost)");
    v("unknown_is_free", unknown_is_free, "plan through unknown cells (else they are obstacles)");
  }
};

class InflatedCostmap {
 public:
  static constexpr float kBlocked = std::numeric_limits<float>::infinity();

  InflatedCostmap(const OccupancyGrid& map, const InflationConfig& config);

  const InflationConfig& config() const { return config_; }
  const OccupancyGrid& grid() const { return field_.grid(); }
  /// Distance to the nearest obstacle, unknown cells counted as obstacles unless unknown_is_free.
  const DistanceField& distance_field() const { return field_; }

  int width() const { return grid().width; }
  int height() const { return grid().height; }
  int index(int col, int row) const { return row * width() + col; }
  /// Cost per metre of a cell: >= 1, or kBlocked.
  float multiplier(int index) const { return multiplier_[static_cast<size_t>(index)]; }
  bool traversable(int col, int row) const {
    return grid().in_bounds(col, row) && multiplier(index(col, row)) != kBlocked;
  }

  /// Cost of the straight segment a-b (its length weighted by the multiplier), or nullopt if
  /// distance_field().distance() drops below robot_radius anywhere on it (exactly, not sampled)
  /// or the segment leaves the span of cell centres.
  std::optional<double> segment_cost(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;

  /// The multiplier at clearance d (same formula as the cells).
  double multiplier_at(double d) const;

 private:
  /// Walks the segment through the cells of the dual grid (corners at cell centres), calling
  /// piece(min_d, mid_d, length) for each piece: the minimum and midpoint of the bilinear
  /// distance on it. Returns false (early) if the segment leaves the span of centres or piece
  /// returns false.
  template <class Piece>
  bool walk(const Eigen::Vector2d& a, const Eigen::Vector2d& b, Piece&& piece) const;

  InflationConfig config_;
  DistanceField field_;
  std::vector<float> multiplier_;
};

}  // namespace stepaside::planning
