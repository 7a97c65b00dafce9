#pragma once
// A* over the 8-connected blocks of an InflatedCostmap: squares of factor x factor cells (1:
// the cells themselves). A block is traversable when all its cells are and costs the largest of
// their multipliers; a step costs its length times the multiplier of the block it enters.
// Diagonal steps may not cut the corner of a blocked block. Together this keeps every step at
// least robot_radius from obstacles along its whole length: the bilinear distance on it is
// interpolated between centres of traversable cells only. The octile distance is the
// heuristic, admissible and consistent because multipliers are >= 1.
//
// Per-block search state sits next to the block's multiplier in one 16-byte node, in a grid with
// a blocked one-block border: one cache line per neighbour and no bounds checks. The state is
// invalidated by a generation counter rather than cleared, so a search costs only the blocks it
// touches.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "planning/inflated_costmap.hpp"

namespace stepaside::planning {

class GridAStar {
 public:
  struct Result {
    std::vector<Eigen::Vector2d> points;  ///< block centres from start to goal; empty if no path
    double cost = 0.0;                    ///< metres, weighted by the multipliers
    int expanded = 0;                     ///< blocks taken off the open list
  };

  GridAStar(const InflatedCostmap& map, int factor);

  int factor() const { return factor_; }
  /// The block containing cell (col, row).
  Eigen::Vector2i block_of(int col, int row) const { return {col / factor_, row / factor_}; }
  bool traversable(const Eigen::Vector2i& block) const;
  Eigen::Vector2d centre(const Eigen::Vector2i& block) const;

  /// Both blocks must be traversable.
  Result search(const Eigen::Vector2i& start, const Eigen::Vector2i& goal);

 private:
  struct Node {
    float g;
    float multiplier;  ///< InflatedCostmap::kBlocked on the border
    std::int32_t parent;
    /// == 2 * generation_: open with a valid g; == 2 * generation_ + 1: closed.
    std::uint32_t stamp;
  };
  int node_of(const Eigen::Vector2i& block) const { return (block.y() + 1) * stride_ + block.x() + 1; }

  int factor_ = 1;
  int blocks_x_ = 0, blocks_y_ = 0;
  int stride_ = 0;  ///< blocks_x_ + 2
  double block_size_ = 0.0;  ///< m
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  std::vector<Node> nodes_;
  std::uint32_t generation_ = 0;
};

}  // namespace stepaside::planning
