#pragma once
// The potential field over the fused local map (paper section IV-B, equations 5-7):
//
//   U(x)     = U_att(x) + U_rep(x)                                          (5)
//   U_att(x) = 1/2 alpha |x - x_g|^2                                         (6)
//   U_rep(x) = 1/2 beta (1/d(x) - 1/d0)^2   if d(x) <= d0, else 0             (7)
//
// with x_g placed from the people's predicted motion (potential_field_goal.hpp). The field is
// discretised on the costmap's cells; a cell whose U exceeds infeasible_threshold is
// infeasible (the paper's "for example, 80-100"), which defines the feasible domain that the
// avoidance point selector samples.
//
// Equation 7 is applied to each layer of the fused map with its own gain and reach, and the two
// terms are added: (beta, d0) for the people's swept footprints (distance d_p) and (beta_static,
// d0_static) for the static obstacles (d_s). The paper's single d(x) = min(d_s, d_p) with one d0
// cannot tell a wall from a person: with d0 = 1.5 m in a 2.2 m corridor every cell feels the
// walls, the potential's valley is the centre line, which is straight in the oncoming path, and
// the robot retreats along it instead of stepping to the wall (the paper's Fig. 6). A wall does
// not move, so its term is a short, steep barrier that only says where the robot fits; a
// person's path is uncertain and keeps the long reach.
//
// The defaults put the people's infeasible iso-line at d_p = 1 / (1/d0 + sqrt(2 T / beta)) =
// 0.39 m: the Go1's 0.36 m circumscribed radius plus about half a cell, so the robot fits beside
// a footprint at any heading. The static barrier is zero beyond 0.24 m and reaches the
// threshold at d_s = 0.229 m (d_s measures to the wall's cell centres, half a 0.05 m cell inside
// its face): the Go1's side 0.054 m from the wall's face, side-on. The robot avoids without
// turning (section IV-C; the local planner's footprint check keeps it off the wall at other
// headings), and equation 8 puts x* where the barrier begins, as near the wall as the robot
// fits; the local planner's band ends there (its hold of 0.26 m from the cell centres shapes
// only the way). How near decides a passing person's room in a 2.2 m corridor: 1.1 m less the
// robot's 0.3 m, a 0.25 m person on the centre line and the wall gap leave 0.5 m of clearance
// only for a gap under 0.05 m. With the barrier from 0.36 m (threshold 0.28 m, until
// 2026-12-17) the robot's side stayed 0.2-0.34 m from the wall while the person passed; from
// 0.28 m (threshold 0.265 m, before 78a23b3) it stood 0.06-0.1 m from it, and 70 of 80 corridor
// runs kept 0.5 m from the people with truth perception (62 with full); from 0.24 m it stands
// 0.015-0.05 m from it (the base's lag carries it a few centimetres past x* as it stops, within
// the goal tolerance), and 77 (73) of 80 runs keep 0.5 m (docs/planning.md).
//
// alpha keeps U_att well under the threshold across the grid (1/2 alpha (7 m)^2 = 25 at the far
// corner), so only obstacles make cells infeasible.

#include <Eigen/Core>
#include <optional>
#include <span>
#include <vector>

#include "planning/local_costmap.hpp"
#include "planning/potential_field_goal.hpp"

namespace stepaside::planning {

struct PotentialFieldConfig {
  double alpha = 1.0;                  ///< 1/m^2 (U is unitless)
  double beta = 50.0;                  ///< m^2
  double d0 = 1.5;                     ///< m, reach of the people's repulsion
  double beta_static = 4400.0;         ///< m^2, gain of the static obstacles' repulsion
  double d0_static = 0.24;             ///< m, reach of the static obstacles' repulsion
  double infeasible_threshold = 90.0;  ///< U above this is infeasible
  /// A path from an infeasible start may cross this much infeasible ground on its way out: from
  /// the centre line of a footprint that reached the robot, across its 0.3 m radius and the
  /// 0.39 m band around it, never a walk through a 0.6 m wide person (U must not rise).
  double max_escape = 0.75;
  AvoidanceGoalConfig goal;

  template <class V>
  void visit(V& v) {
    v("alpha", alpha, "gain of the attractive potential, equation 6, 1/m^2");
    v("beta", beta, "gain of the repulsive potential, equation 7, m^2");
    v("d0", d0, "distance beyond which a person's swept footprint exerts no repulsion, equation 7, m");
    v("beta_static", beta_static, "gain of the static obstacles' repulsion, equation 7, m^2");
    v("d0_static", d0_static, "distance beyond which static obstacles exert no repulsion, equation 7, m");
    v("infeasible_threshold", infeasible_threshold, "cells with U above this are infeasible");
    v("max_escape", max_escape, "infeasible length a path may cross to leave an infeasible start, m");
    v("goal", goal, "placement of the attractive goal x_g from the people's predicted motion");
  }
};

class PotentialField {
 public:
  /// Throws std::invalid_argument unless alpha, beta >= 0 and d0, d0_static,
  /// infeasible_threshold > 0 (all finite), max_escape >= 0, and the goal distances are >= 0.
  explicit PotentialField(const PotentialFieldConfig& config = {});

  /// Places x_g from the people around the costmap's robot position (potential_field_goal.hpp;
  /// `previous_goal` is the last cycle's x_g of the same encounter, which keeps the side, and
  /// `previous_point` the avoidance point chosen for it) and computes U on every cell of the
  /// costmap. The goal is reachable when it is feasible, the static obstacles' U_rep there is at
  /// most goal.max_potential, and it is path_feasible() from the robot under U_rep alone.
  void compute(const LocalCostmap& costmap, std::span<const prediction::PredictedPerson> people,
               const std::optional<AvoidanceGoal>& previous_goal = std::nullopt,
               const std::optional<Eigen::Vector2d>& previous_point = std::nullopt);
  /// The same with x_g given (the robot's navigation target, a fallback point); throws
  /// std::invalid_argument if it is not finite.
  void compute(const LocalCostmap& costmap, const Eigen::Vector2d& goal);

  const AvoidanceGoal& goal() const { return goal_; }
  /// Equation 7 at distance d from a person's swept footprint (+inf at d <= 0).
  double repulsive(double d) const { return repulsive(d, config_.beta, config_.d0); }
  /// Equation 7 at distance d from a static obstacle, with beta_static and d0_static (+inf at
  /// d <= 0).
  double repulsive_static(double d) const { return repulsive(d, config_.beta_static, config_.d0_static); }
  /// Equation 6 at x for the current goal.
  double attractive(const Eigen::Vector2d& x) const;
  /// The distance from a swept footprint at which its U_rep reaches the threshold: closer
  /// cells are infeasible.
  double min_clearance() const { return min_clearance(config_.beta, config_.d0); }
  /// The same for static obstacles.
  double min_static_clearance() const { return min_clearance(config_.beta_static, config_.d0_static); }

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
  double repulsive(double d, double beta, double d0) const;
  /// Equation 7 solved for U_rep = infeasible_threshold (0 when beta = 0: only obstacles
  /// themselves are infeasible).
  double min_clearance(double beta, double d0) const;
  /// Fills values_ with U_rep from the costmap's two distance fields.
  void compute_repulsive(const LocalCostmap& costmap);
  /// Adds U_att for goal_ to values_.
  void add_attractive();
  /// The cell of p, or false outside the grid.
  bool cell(const Eigen::Vector2d& p, int& col, int& row) const;

  PotentialFieldConfig config_;
  AvoidanceGoal goal_;
  int width_ = 0, height_ = 0;
  double resolution_ = 0.05;
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  std::vector<float> values_;
};

}  // namespace stepaside::planning
