#include "perception/assignment.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace stepaside::perception {

namespace {

// Rows <= cols. Rows are added one at a time; each addition grows a tree of tight edges
// (reduced cost zero under the potentials u, v) from the new row until it reaches a free
// column, raising the potentials by the least slack whenever the tree is stuck, then flips the
// path. Column 0 is a virtual column that holds the row being added.
std::vector<int> assign_wide(const Eigen::MatrixXd& c) {
  const int n = static_cast<int>(c.rows()), m = static_cast<int>(c.cols());
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(n + 1, 0.0), v(m + 1, 0.0);
  std::vector<int> row_of(m + 1, 0), came_from(m + 1, 0);  // 1-based rows; 0 = free
  for (int r = 1; r <= n; ++r) {
    row_of[0] = r;
    int col = 0;
    std::vector<double> slack(m + 1, inf);
    std::vector<char> in_tree(m + 1, 0);
    do {
      in_tree[col] = 1;
      const int row = row_of[col];
      double delta = inf;
      int next = 0;
      for (int j = 1; j <= m; ++j) {
        if (in_tree[j]) continue;
        const double reduced = c(row - 1, j - 1) - u[row] - v[j];
        if (reduced < slack[j]) {
          slack[j] = reduced;
          came_from[j] = col;
        }
        if (slack[j] < delta) {
          delta = slack[j];
          next = j;
        }
      }
      for (int j = 0; j <= m; ++j) {
        if (in_tree[j]) {
          u[row_of[j]] += delta;
          v[j] -= delta;
        } else {
          slack[j] -= delta;
        }
      }
      col = next;
    } while (row_of[col] != 0);
    while (col != 0) {  // flip the augmenting path back to the virtual column
      const int prev = came_from[col];
      row_of[col] = row_of[prev];
      col = prev;
    }
  }
  std::vector<int> assignment(n, -1);
  for (int j = 1; j <= m; ++j)
    if (row_of[j] != 0) assignment[row_of[j] - 1] = j - 1;
  return assignment;
}

}  // namespace

std::vector<int> assign_min_cost(const Eigen::MatrixXd& cost, double max_cost) {
  if (!cost.allFinite()) throw std::invalid_argument("assign_min_cost: costs must be finite");
  if (!(std::isfinite(max_cost) && max_cost >= 0.0))
    throw std::invalid_argument("assign_min_cost: max_cost must be finite and >= 0");
  const auto rows = static_cast<int>(cost.rows()), cols = static_cast<int>(cost.cols());
  std::vector<int> assignment(rows, -1);
  if (rows == 0 || cols == 0) return assignment;
  // Pairs beyond the gate cost more than any set of pairs within it, so the optimum keeps as
  // many gated pairs as possible and, among those, the cheapest; the rest are dropped below.
  const double beyond = (max_cost + 1.0) * static_cast<double>(std::min(rows, cols) + 1);
  const Eigen::MatrixXd gated = (cost.array() > max_cost).select(beyond, cost);
  if (rows <= cols) {
    assignment = assign_wide(gated);
  } else {
    const std::vector<int> by_col = assign_wide(gated.transpose());
    for (int j = 0; j < cols; ++j)
      if (by_col[j] >= 0) assignment[by_col[j]] = j;
  }
  for (int r = 0; r < rows; ++r)
    if (assignment[r] >= 0 && cost(r, assignment[r]) > max_cost) assignment[r] = -1;
  return assignment;
}

}  // namespace stepaside::perception
