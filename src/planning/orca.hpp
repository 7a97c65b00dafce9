#pragma once
// Optimal Reciprocal Collision Avoidance (van den Berg, Guy, Lin, Manocha, "Reciprocal n-body
// collision avoidance", ISRR 2011) for a holonomic robot among people and static obstacles:
// the `orca` baseline controller of issue 7. The quadruped walks omnidirectionally, so the
// holonomic model applies as it is.
//
// For a neighbour B at relative position p = p_B - p_A with combined radius r, the velocity
// obstacle for time horizon tau is (paper eq. 2)
//
//   VO^tau_A|B = { v : exists t in [0, tau] with t v in D(p, r) },
//
// a cone from the origin tangent to D(p / tau, r / tau), cut off by that disc. With
// w = v_A^opt - v_B^opt the relative optimisation velocity, u is the smallest change of w that
// takes it to the boundary of VO and n the outward normal there (eq. 4); then
//
//   ORCA^tau_A|B = { v : (v - (v_A^opt + s u)) . n >= 0 }                       (eq. 5)
//
// with s = 1/2 when B is assumed to take the other half (people, `responsibility`) and s = 1
// for static obstacles, which do not move (section 5.2). Already overlapping (|p| < r), the
// cut-off disc of the time step is used instead, which pushes the robot apart within one step
// (section 5.1). v_A^opt is the robot's current velocity and v_B^opt the person's (the paper's
// choice for agents); for a static obstacle this places the half-plane on the tangent of its
// velocity obstacle, which always admits v = 0 unless the robot already overlaps it.
//
// The new velocity is the 2D linear program of orca_linear_program.hpp over these half-planes,
// any extra hard half-planes (the robot's own velocity limits) and the speed disc; when it is
// infeasible, the 3D program's least-violating velocity, with the obstacle and limit half-planes
// kept hard unless they conflict among themselves (the robot already pressed between
// obstacles), in which case all constraints are relaxed together.
//
// Bad input never throws: a robot state that is not finite gives zero velocity and says so;
// people and obstacles that are not finite are skipped and counted.

#include <Eigen/Core>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "planning/orca_config.hpp"
#include "planning/orca_linear_program.hpp"

namespace stepaside::planning {

/// A moving neighbour: a person (map frame).
struct OrcaNeighbour {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  ///< m
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();  ///< m/s
  double radius = 0.3;                                  ///< m
};

struct OrcaQuery {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();            ///< robot, map frame, m
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();            ///< robot's current velocity (v^opt), m/s
  Eigen::Vector2d preferred_velocity = Eigen::Vector2d::Zero();  ///< where it would go alone, m/s
  std::span<const OrcaNeighbour> people;
  /// Static obstacles as discs of obstacle_radius (occupied cell centres, for instance).
  std::span<const Eigen::Vector2d> obstacles;
  double obstacle_radius = 0.0;  ///< m
  /// Further half-planes the velocity must satisfy, like obstacles (the robot's limits).
  std::span<const HalfPlane> limits;
  /// The control period, s: the horizon of the velocity obstacle of an overlapping neighbour.
  double time_step = 0.1;
};

struct OrcaResult {
  enum class Status {
    kOk,            ///< the nearest admissible velocity to the preferred one
    kLeastViolating,  ///< no velocity meets every constraint: the 3D program's
    kInvalidInput,  ///< robot position, velocity, preferred velocity or time step not finite: zero
  };
  Status status = Status::kInvalidInput;
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();  ///< m/s, map frame
  std::string message;                                 ///< why, when not kOk
  /// The half-planes in the order solved: the hard ones first (limits, then obstacles), then
  /// one per person considered.
  std::vector<HalfPlane> constraints;
  int limit_constraints = 0;
  int obstacle_constraints = 0;
  int people_constraints = 0;
  int skipped_people = 0;     ///< not finite (position, velocity, or radius)
  int skipped_obstacles = 0;  ///< not finite
  bool fallback = false;      ///< the 3D program was used
  /// The obstacles and limits conflicted among themselves, so they were relaxed with the people.
  bool hard_relaxed = false;
  double max_violation = 0.0;  ///< largest violation of any constraint by `velocity`, m/s

  bool ok() const { return status == Status::kOk; }
};

std::string_view to_string(OrcaResult::Status status);

/// The ORCA half-plane of eq. 5 for one neighbour. relative_position = p_B - p_A,
/// relative_velocity = v_A^opt - v_B^opt, `share` the responsibility s. Used for the time
/// horizon while the discs are apart and for time_step once they overlap.
HalfPlane orca_half_plane(const Eigen::Vector2d& relative_position, const Eigen::Vector2d& relative_velocity,
                          double combined_radius, double time_horizon, double time_step, double share,
                          const Eigen::Vector2d& own_velocity);

class Orca {
 public:
  /// Throws std::invalid_argument for a config that cannot work (a horizon, speed or radius
  /// not finite and positive where it must be, responsibility outside (0, 1], no neighbours).
  explicit Orca(const OrcaConfig& config = {});

  /// One velocity selection. Never throws on bad input: the status says what happened.
  OrcaResult select(const OrcaQuery& query) const;

  /// Obstacles (discs of obstacle_radius) farther than this from the robot are left out: their
  /// velocity obstacles lie beyond the speed disc (time_horizon_obstacles * max_speed + radii).
  double obstacle_range(double obstacle_radius) const;

  const OrcaConfig& config() const { return config_; }

 private:
  OrcaConfig config_;
};

}  // namespace stepaside::planning
