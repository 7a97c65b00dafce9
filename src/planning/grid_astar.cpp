#include "planning/grid_astar.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <queue>

namespace stepaside::planning {
namespace {

// An open-list entry is one integer: the bits of f (a non-negative float, whose bit pattern
// orders like the value) above the node index, so the heap compares and moves 8 bytes.
std::uint64_t entry(float f, int node) {
  std::uint32_t bits;
  std::memcpy(&bits, &f, sizeof bits);
  return (static_cast<std::uint64_t>(bits) << 32) | static_cast<std::uint32_t>(node);
}
int node_in(std::uint64_t entry) { return static_cast<int>(entry & 0xffffffffu); }

// The heuristic is scaled by this much over 1 so that among (nearly) equal f the deepest node
// comes first: on open ground the search follows one of the many equally short paths instead
// of widening over all of them. Paths are at most 0.1 % costlier than optimal.
constexpr float kTieBreak = 1.001f;

}  // namespace

GridAStar::GridAStar(const InflatedCostmap& map, int factor)
    : factor_(std::max(1, factor)),
      blocks_x_(map.width() / factor_),
      blocks_y_(map.height() / factor_),
      stride_(blocks_x_ + 2),
      block_size_(map.grid().resolution * factor_),
      origin_(map.grid().origin) {
  nodes_.assign(static_cast<size_t>(stride_) * (blocks_y_ + 2), Node{0.0f, InflatedCostmap::kBlocked, -1, 0u});
  for (int by = 0; by < blocks_y_; ++by) {
    for (int bx = 0; bx < blocks_x_; ++bx) {
      float worst = 1.0f;
      for (int r = by * factor_; r < (by + 1) * factor_; ++r)
        for (int c = bx * factor_; c < (bx + 1) * factor_; ++c) worst = std::max(worst, map.multiplier(map.index(c, r)));
      nodes_[static_cast<size_t>(node_of({bx, by}))].multiplier = worst;
    }
  }
}

bool GridAStar::traversable(const Eigen::Vector2i& block) const {
  return block.x() >= 0 && block.y() >= 0 && block.x() < blocks_x_ && block.y() < blocks_y_ &&
         nodes_[static_cast<size_t>(node_of(block))].multiplier != InflatedCostmap::kBlocked;
}

Eigen::Vector2d GridAStar::centre(const Eigen::Vector2i& block) const {
  return origin_ + block_size_ * (block.cast<double>() + Eigen::Vector2d(0.5, 0.5));
}

GridAStar::Result GridAStar::search(const Eigen::Vector2i& start_block, const Eigen::Vector2i& goal_block) {
  if (generation_ >= 0x7fffffffu) {
    for (Node& n : nodes_) n.stamp = 0u;
    generation_ = 0;
  }
  ++generation_;
  const std::uint32_t open = 2 * generation_, closed = open + 1;
  const int start = node_of(start_block), goal = node_of(goal_block);
  const float size = static_cast<float>(block_size_);
  const float diagonal_extra = static_cast<float>(M_SQRT2 - 1.0);
  const auto heuristic = [&](int node) {
    const int dx = std::abs(node % stride_ - goal % stride_), dy = std::abs(node / stride_ - goal / stride_);
    return kTieBreak * size *
           (static_cast<float>(std::max(dx, dy)) + diagonal_extra * static_cast<float>(std::min(dx, dy)));
  };
  const int step[8] = {1, -1, stride_, -stride_, stride_ + 1, -stride_ + 1, stride_ - 1, -stride_ - 1};
  // The two orthogonal neighbours a diagonal step passes between.
  const int side_a[4] = {1, 1, -1, -1}, side_b[4] = {stride_, -stride_, stride_, -stride_};
  const float length[2] = {size, static_cast<float>(block_size_ * M_SQRT2)};

  std::vector<std::uint64_t> storage;
  storage.reserve(4096);
  std::priority_queue<std::uint64_t, std::vector<std::uint64_t>, std::greater<>> heap(std::greater<>(),
                                                                                      std::move(storage));
  nodes_[start].g = 0.0f;
  nodes_[start].stamp = open;
  heap.push(entry(heuristic(start), start));

  Result result;
  while (!heap.empty()) {
    const int node = node_in(heap.top());
    heap.pop();
    Node& current = nodes_[node];
    if (current.stamp == closed) continue;  // a stale duplicate of an improved entry
    current.stamp = closed;
    ++result.expanded;
    if (node == goal) break;
    for (int k = 0; k < 8; ++k) {
      const int next = node + step[k];
      Node& n = nodes_[next];
      if (n.multiplier == InflatedCostmap::kBlocked || n.stamp == closed) continue;
      if (k >= 4 && (nodes_[node + side_a[k - 4]].multiplier == InflatedCostmap::kBlocked ||
                     nodes_[node + side_b[k - 4]].multiplier == InflatedCostmap::kBlocked))
        continue;  // no corner cutting
      const float g = current.g + length[k >= 4] * n.multiplier;
      if (n.stamp == open && g >= n.g) continue;
      n.g = g;
      n.parent = node;
      n.stamp = open;
      heap.push(entry(g + heuristic(next), next));
    }
  }
  if (nodes_[goal].stamp != closed) return result;

  result.cost = nodes_[goal].g;
  for (int node = goal;; node = nodes_[node].parent) {
    result.points.push_back(centre({node % stride_ - 1, node / stride_ - 1}));
    if (node == start) break;
  }
  std::reverse(result.points.begin(), result.points.end());
  return result;
}

}  // namespace stepaside::planning
