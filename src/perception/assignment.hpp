#pragma once
// Globally optimal one-to-one assignment (the Hungarian method, as shortest augmenting paths
// with row and column potentials, O(n^2 m)). The tracker uses it to pair clusters with tracks
// by the total of their centroid distances (equation 4) instead of greedily, which is what
// keeps two people who cross from swapping identities.

#include <Eigen/Core>
#include <vector>

namespace stepaside::perception {

/// For a rows x cols cost matrix (any shape, finite entries), the column assigned to each row,
/// or -1. Only pairs costing at most `max_cost` (the gate) are made: as many of them as
/// possible, and of those sets the one with the least summed cost. Throws
/// std::invalid_argument on a non-finite cost or gate.
std::vector<int> assign_min_cost(const Eigen::MatrixXd& cost, double max_cost);

}  // namespace stepaside::perception
