#pragma once
// The potential field over the fused local map (paper section IV-B, equations 5-7):
//
//   U(x)     = U_att(x) + U_rep(x)                                          (5)
//   U_att(x) = 1/2 alpha |x - x_g|^2                                         (6)
//   U_rep(x) = 1/2 beta (1/d(x) - 1/d0)^2   if d(x) <= d0, else 0             (7)
//
// with d(x) the LocalCostmap's distance to the nearest static or swept dynamic obstacle, and
// x_g placed from the people's predicted motion (potential_field_goal.hpp). The field is
// discretised on the costmap's cells; a cell whose U exceeds infeasible_threshold is
// infeasible (the paper's "for example, 80-100"), which defines the feasible domain that the
// avoidance point selector samples.
//
// The defaults put the infeasible iso-line of U_rep at d = 1 / (1/d0 + sqrt(2 T / beta)) = 0.39 m:
// the Go1's 0.36 m circumscribed radius plus about half a cell, so a feasible cell is one where
// the robot fits at any heading. alpha keeps U_att well under the threshold across the grid
// (1/2 alpha (7 m)^2 = 25 at the far corner), so only obstacles make cells infeasible.

#include <Eigen/Core>
#include <span>
#include <vector>

#include "planning/local_costmap.hpp"
#include "planning/potential_field_goal.hpp"

namespace stepaside::planning {

struct PotentialFieldConfig {
  double alpha = 1.0;                  ///< 1/m^2 (U is unitless)
  double beta = 50.0;                  ///< m^2
  double d0 = 1.5;                     ///< m
  double infeasible_threshold = 90.0;  ///< U above this is infeasible
  /// A path from an infeasible start may cross this much infeasible ground on its way out: a
  /// step out of the 0.39 m band around a footprint, never a walk through a 0.6 m wide person.
  double max_escape = 0.6;
  AvoidanceGoalConfig goal;

  template <class V>
  void visit(V& v) {
    v("alpha", alpha, "gain of the attractive potential, equation 6, 1/m^2");
    v("beta", beta, "gain of the repulsive potential, equation 7, m^2");
    v("d0", d0, "distance beyond which obstacles exert no repulsion, equation 7, m");
    v("infeasible_threshold", infeasible_threshold, "cells with U above this are infeasible");
    v("max_escape", max_escape, "infeasible length a path may cross to leave an infeasible start, m");
    v("goal", goal, "placement of the attractive goal x_g from the people's predicted motion");
  }
};

class PotentialField {
 public:
  /// Throws std::invalid_argument unless alpha, beta >= 0 and d0, infeasible_threshold > 0
  /// (all finite), max_escape >= 0, and the goal distances are >= 0.
  explicit PotentialField(const PotentialFieldConfig& config = {});

  /// Places x_g from the people around the costmap's robot position (potential_field_goal.hpp)
  /// and computes U on every cell of the costmap. The goal is reachable when it is in the grid
  /// and path_feasible() from the robot under U_rep alone.
  void compute(const LocalCostmap& costmap, std::span<const prediction::PredictedPerson> people);
  /// The same with x_g given (the robot's navigation target, a fallback point); throws
  /// std::invalid_argument if it is not finite.
  void compute(const LocalCostmap& costmap, const Eigen::Vector2d& goal);

  const AvoidanceGoal& goal() const { return goal_; }
  /// Equation 7 at distance d (+inf at d <= 0).
  double repulsive(double d) const;
  /// Equation 6 at x for the current goal.
  double attractive(const Eigen::Vector2d& x) const;
  /// The clearance at which U_rep reaches the threshold: closer cells are infeasible.
  double min_clearance() const { return min_clearance_; }

  /// U at a cell (float, +inf on obstacles).
  float at(int col, int row) const { return values_[static_cast<size_t>(row) * width_ + col]; }
  /// U of the cell containing p; +inf outside the grid.
  double value(const Eigen::Vector2d& p) const;
  /// U(p) <= infeasible_threshold (false outside the grid).
  bool feasible(const Eigen::Vector2d& p) const;
  /// Whether the straight path a-b stays on feasible cells, sampled every half cell. A path that
  /// starts on an infeasible cell may leave it within max_escape while U does not increase (the
  /// robot may step out of a swept footprint that reached it, not deeper in or through it), and
  /// must stay feasible after that.
  bool path_feasible(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;

  int width() const { return width_; }
  int height() const { return height_; }
  const PotentialFieldConfig& config() const { return config_; }

 private:
  /// Fills values_ with U_rep from the costmap's distance field.
  void compute_repulsive(const LocalCostmap& costmap);
  /// Adds U_att for goal_ to values_.
  void add_attractive();
  /// The cell of p, or false outside the grid.
  bool cell(const Eigen::Vector2d& p, int& col, int& row) const;

  PotentialFieldConfig config_;
  double min_clearance_;
  AvoidanceGoal goal_;
  int width_ = 0, height_ = 0;
  double resolution_ = 0.05;
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  std::vector<float> values_;
};

}  // namespace stepaside::planning
