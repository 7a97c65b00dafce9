#pragma once
// Avoidance-point selection (paper section IV-B): candidates are sampled from the robot's pose in
// the potential field's feasible domain, and the one maximising
//
//   Q(x) = w_safe S(x) - w_dist D(x, x_start) - w_pot U(x) - w_hyst H(x, x_prev)      (8)
//
// is the avoidance point x*. S is the safety margin d_p(x) (saturated at safety_saturation: beyond
// the conflict radius more room is not more safety, and an unbounded S would send the robot to
// the far edge of the map), D the path length from the robot, U the potential of equations 5-7,
// H the distance to the previously chosen point (0 when there is none).
//
// The obstacle boundary S measures to is the people's swept footprints (LocalCostmap's d_p),
// not the walls: with walls in S the safest place in a corridor is its centre line, which is
// where the person walks. Static obstacles still shape the choice through U (equation 7 with
// their own reach) and feasibility.
//
// Two samplers:
//   - direct (the paper's simplified variant): uniform samples within sample_radius of the robot
//     (and on the map), each joined to the
//     robot by a straight line; a sample is rejected if its cell is infeasible or the line
//     crosses an infeasible cell (PotentialField::path_feasible);
//   - RRT tree (the paper's "full tree extension"), for non-convex free space such as a corridor
//     with a corner: each sample extends the nearest tree node by at most rrt_step towards it;
//     every node is a candidate and D is its path length along the tree.
// Staying is always a candidate when it is feasible, so staying put competes: the robot's own
// position, or for a walking robot where it comes to rest if it brakes now
// (AvoidanceRequest::stopping_point, with a straight path there); so is the field's goal x_g
// when the robot can go straight there, so that the minimum of U_att is not found only as well
// as the samples happen to fall (in a corridor most of the local map's samples land beyond the
// walls).
//
// So is the previous x* while it is still feasible and reachable: a robot that chose to stay
// while walking would otherwise find a new stopping point further on each cycle, and follow it.
//
// While x_g holds a side step whose side is out of reach (AvoidanceGoal::held_side), x* is
// taken from the candidates on x_g's side of the nearest oncoming person's path, the previous
// x* among them, when there are any.
//
// When no candidate is feasible the selector falls back, and says so in the result: it retreats
// fallback_distance along the way the robot came (its recent positions), unless that way leads
// into someone's path (toward someone catching up from behind, or into or across the lane of
// anyone coming closer), or else out of the people's way: of
// fallback_directions points fallback_distance away, the one whose straight walk there keeps
// the robot farthest from everyone's predicted motion (fallback_horizon), or, with nobody around
// or every way blocked by static obstacles, it stays where it is.
//
// Sampling is deterministic: every call draws from a fresh Rng seeded with `seed`.

#include <Eigen/Core>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "planning/local_costmap.hpp"
#include "planning/potential_field.hpp"

namespace stepaside::planning {

struct AvoidancePointConfig {
  int samples = 500;                ///< candidates drawn (tree: extension attempts)
  /// Samples are drawn within this of the robot (and within the map): a step aside, not a walk
  /// across the local map, and four times denser than over the whole 10 m map.
  double sample_radius = 3.0;
  bool rrt_tree = false;            ///< grow a tree instead of straight lines from the robot
  double rrt_step = 0.4;            ///< m, longest tree edge
  double w_safe = 1.0;              ///< per m of S
  double w_dist = 0.1;              ///< per m of path
  double w_pot = 0.5;               ///< per unit of U
  double w_hyst = 0.2;              ///< per m from the previous point
  double safety_saturation = 1.5;   ///< m, S = min(d(x), this)
  /// The people's part of U in Q is capped at this (see score()).
  double people_potential_saturation = 2.0;
  double fallback_distance = 1.0;   ///< m, how far a fallback retreats
  /// The way out of the people's way is chosen among this many directions, evenly spaced. Away
  /// from where the people stood, a robot that someone was catching up with fled ahead of them,
  /// in their lane, and was reached (crowd_replay, full perception).
  int fallback_directions = 16;
  /// Each is walked at this speed (the pipeline's nominal_speed) and then held, and scored by
  /// its closest approach to each person's constant-velocity prediction over fallback_horizon,
  /// counted up to safety_saturation, less w_hyst per metre from the previous x*. The horizon is
  /// the swept footprints' (LocalCostmap's sweep_time) that left nothing feasible: over a shorter
  /// one, a way ahead of someone catching up looks clear because they arrive after it ends.
  double fallback_speed = 0.8;      ///< m/s
  double fallback_horizon = 5.0;    ///< s
  /// The way back counts as leading into the path of someone coming closer when, ahead of
  /// them, its end lies across the line they walk from the robot, or within this of that line
  /// and either more than fallback_lane_tolerance nearer to it than the robot stands or, for
  /// someone catching up from behind (walking the way the robot faces), nearer to them than the
  /// robot is: the Go1's 0.15 m half width side-on, a 0.25 m person and 0.2 m
  /// (AvoidanceGoalConfig::min_side_clearance).
  double fallback_lane = 0.6;       ///< m
  /// A heading estimate a few degrees off tilts someone's line toward a way back that runs
  /// parallel to it: 0.06 m over the 1 m of fallback_distance for 3.3 degrees.
  double fallback_lane_tolerance = 0.1;  ///< m
  int seed = 1;

  template <class V>
  void visit(V& v) {
    v("samples", samples, "candidates sampled (with rrt_tree: tree extension attempts)");
    v("sample_radius", sample_radius, "candidates are sampled within this distance of the robot, m");
    v("rrt_tree", rrt_tree, "grow an RRT tree from the robot instead of straight-line samples");
    v("rrt_step", rrt_step, "longest edge of the RRT tree, m");
    v("w_safe", w_safe, "weight of the safety margin S in Q (equation 8), 1/m");
    v("w_dist", w_dist, "weight of the path length D in Q (equation 8), 1/m");
    v("w_pot", w_pot, "weight of the potential U in Q (equation 8)");
    v("w_hyst", w_hyst, "weight of the jump H from the previous avoidance point in Q (equation 8), 1/m");
    v("safety_saturation", safety_saturation, "S is d(x) capped at this, m");
    v("people_potential_saturation", people_potential_saturation,
      "the people's repulsion U_rep counts in Q (equation 8) up to this value");
    v("fallback_distance", fallback_distance, "how far the fallback retreats when nothing is feasible, m");
    v("fallback_directions", fallback_directions,
      "directions tried for the way out of the people's way when nothing is feasible");
    v("fallback_speed", fallback_speed, "speed at which each way out is walked when it is scored, m/s");
    v("fallback_horizon", fallback_horizon,
      "each way out is scored by its closest approach to the people's predictions over this time, s");
    v("fallback_lane", fallback_lane,
      "the way back is not taken when it ends within this of the path ahead of someone coming closer and either "
      "nearer to that path than the robot (by fallback_lane_tolerance) or, if they catch up from behind, nearer to "
      "them; nor when it ends across that path from the robot, m");
    v("fallback_lane_tolerance", fallback_lane_tolerance,
      "how much nearer to someone's path than the robot the way back may end before it counts as leading into it, m");
    v("seed", seed, "seed of the sampler (each call starts from it)");
  }
};

/// One scored candidate, with the terms of equation 8.
struct AvoidanceCandidate {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double safety = 0.0;      ///< S, m
  double distance = 0.0;    ///< D, m
  double potential = 0.0;   ///< U as Q counts it: U_att + U_rep(static) + min(U_rep(people), saturation)
  double hysteresis = 0.0;  ///< H, m
  double score = 0.0;       ///< Q
  int parent = -1;          ///< RRT tree: index of the parent candidate (-1: the robot)
};

enum class AvoidanceOutcome {
  kSelected,                  ///< the best feasible candidate
  kFallbackRetreatAlongPath,  ///< nothing feasible: back along the way the robot came
  kFallbackAwayFromPeople,    ///< nothing feasible, no way back (or it leads to someone): out of the people's way
  kFallbackStay,              ///< nothing feasible, no past path, nobody around: stay
};
const char* to_string(AvoidanceOutcome outcome);

struct AvoidanceChoice {
  AvoidanceOutcome outcome = AvoidanceOutcome::kSelected;
  Eigen::Vector2d point = Eigen::Vector2d::Zero();  ///< x*, m, map frame
  /// From the robot to x*: two points for a direct candidate or a fallback, the tree branch
  /// for an RRT candidate.
  std::vector<Eigen::Vector2d> path;
  std::vector<AvoidanceCandidate> candidates;  ///< every feasible candidate, scored
  int best = -1;                               ///< index into candidates (-1 for a fallback)
  int rejected_infeasible = 0;                 ///< samples on infeasible cells
  int rejected_path = 0;                       ///< samples whose path crosses an infeasible cell
  std::string message;                         ///< what was chosen and why, for the report
};

/// What the selector needs besides the maps; plain values the pipeline fills.
struct AvoidanceRequest {
  Eigen::Vector2d robot = Eigen::Vector2d::Zero();   ///< x_start, map frame
  double robot_yaw = 0.0;                            ///< rad, map frame: where the robot faces
  std::optional<Eigen::Vector2d> previous_point;     ///< x_prev, the last cycle's x*
  /// Where the robot comes to rest if it brakes now (unset or non-finite: x_start). It is the
  /// candidate for staying.
  std::optional<Eigen::Vector2d> stopping_point;
  std::span<const Eigen::Vector2d> came_from;        ///< the robot's recent positions, oldest first
  std::span<const prediction::PredictedPerson> people;
};

class AvoidancePointSelector {
 public:
  /// Throws std::invalid_argument for a config that cannot work (samples < 0, rrt_step <= 0,
  /// sample_radius <= 0, fallback_directions < 1, fallback_speed <= 0, negative weights,
  /// distances or times).
  explicit AvoidancePointSelector(const AvoidancePointConfig& config = {});

  /// Samples, scores and picks x* on `field` (computed on `costmap`). A robot position that is
  /// not finite gets the fallback that needs no position: it stays, and the message says why.
  AvoidanceChoice select(const LocalCostmap& costmap, const PotentialField& field,
                         const AvoidanceRequest& request) const;

  const AvoidancePointConfig& config() const { return config_; }

 private:
  /// Equation 8 for a feasible point reached by a path of length `path_length`.
  AvoidanceCandidate score(const LocalCostmap& costmap, const PotentialField& field, const AvoidanceRequest& request,
                           const Eigen::Vector2d& x, double path_length) const;
  void sample_direct(const LocalCostmap& costmap, const PotentialField& field, const AvoidanceRequest& request,
                     AvoidanceChoice& choice) const;
  void sample_tree(const LocalCostmap& costmap, const PotentialField& field, const AvoidanceRequest& request,
                   AvoidanceChoice& choice) const;
  void fall_back(const LocalCostmap& costmap, const PotentialField& field, const AvoidanceRequest& request,
                 AvoidanceChoice& choice) const;

  AvoidancePointConfig config_;
};

}  // namespace stepaside::planning
