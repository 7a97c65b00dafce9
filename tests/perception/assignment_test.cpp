#include "perception/assignment.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <stdexcept>

#include "core/random.hpp"

namespace stepaside::perception {
namespace {

// Brute force over every injective row -> column map (with rows left out): the most pairs
// within the gate, then the least total cost.
std::pair<int, double> best_by_brute_force(const Eigen::MatrixXd& c, double gate) {
  const int n = static_cast<int>(c.rows()), m = static_cast<int>(c.cols());
  std::pair<int, double> best{0, 0.0};
  std::vector<int> pick(n, -1);
  std::vector<char> taken(m, 0);
  auto recurse = [&](auto& self, int r, int pairs, double total) -> void {
    if (r == n) {
      if (pairs > best.first || (pairs == best.first && total < best.second - 1e-12)) best = {pairs, total};
      return;
    }
    self(self, r + 1, pairs, total);
    for (int j = 0; j < m; ++j) {
      if (taken[j] || c(r, j) > gate) continue;
      taken[j] = 1;
      self(self, r + 1, pairs + 1, total + c(r, j));
      taken[j] = 0;
    }
  };
  recurse(recurse, 0, 0, 0.0);
  return best;
}

TEST(AssignMinCost, MatchesBruteForceOnRandomMatrices) {
  Rng rng(7);
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 1 + static_cast<int>(rng.uniform(0.0, 5.0)), m = 1 + static_cast<int>(rng.uniform(0.0, 5.0));
    Eigen::MatrixXd c(n, m);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < m; ++j) c(i, j) = rng.uniform(0.0, 2.0);
    const double gate = rng.uniform(0.3, 2.0);
    const std::vector<int> a = assign_min_cost(c, gate);
    ASSERT_EQ(a.size(), static_cast<std::size_t>(n));
    int pairs = 0;
    double total = 0.0;
    std::vector<int> cols;
    for (int i = 0; i < n; ++i) {
      if (a[i] < 0) continue;
      ASSERT_LE(c(i, a[i]), gate);
      ++pairs;
      total += c(i, a[i]);
      cols.push_back(a[i]);
    }
    std::sort(cols.begin(), cols.end());
    EXPECT_EQ(std::adjacent_find(cols.begin(), cols.end()), cols.end()) << "a column used twice";
    const auto [best_pairs, best_total] = best_by_brute_force(c, gate);
    EXPECT_EQ(pairs, best_pairs) << trial;
    EXPECT_NEAR(total, best_total, 1e-9) << trial;
  }
}

// Greedy nearest-first would take the 0.9 pair and leave the other row out of the gate.
TEST(AssignMinCost, PrefersTwoPairsOverTheSingleCheapest) {
  Eigen::MatrixXd c(2, 2);
  c << 0.5, 0.1,  //
      0.2, 2.0;
  const std::vector<int> a = assign_min_cost(c, 1.0);
  EXPECT_EQ(a, (std::vector<int>{1, 0}));
  c << 0.5, 0.1,  //
      3.0, 2.0;
  EXPECT_EQ(assign_min_cost(c, 1.0), (std::vector<int>{1, -1}));
}

TEST(AssignMinCost, EmptyAndBadInput) {
  EXPECT_TRUE(assign_min_cost(Eigen::MatrixXd(0, 3), 1.0).empty());
  EXPECT_EQ(assign_min_cost(Eigen::MatrixXd(2, 0), 1.0), (std::vector<int>{-1, -1}));
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(2, 2);
  c(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(assign_min_cost(c, 1.0), std::invalid_argument);
  EXPECT_THROW(assign_min_cost(Eigen::MatrixXd::Zero(1, 1), std::numeric_limits<double>::infinity()),
               std::invalid_argument);
}

}  // namespace
}  // namespace stepaside::perception
