#pragma once
// The figures every closed-loop run reports (docs/benchmark.md): safety (collisions, clearance,
// time in people's personal and social space), how much the robot disturbed people against the
// counterfactual run without it (extra travel time, path deviation, lowest speed), and how well
// the robot did its task (success, time to goal or return-to-home error, time yielding,
// behaviour switches, reaction margin).
//
// Everything is computed from traces sampled once per control period, so the same code scores
// any controller and hand-made trajectories in tests.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "behavior/conflict_manager.hpp"
#include "core/pose.hpp"
#include "core/task.hpp"

namespace stepaside::eval {

struct MetricsConfig {
  double personal_space = 0.5;  ///< m, footprint-to-person gap (Hall's personal zone as used by the paper's metrics)
  double social_space = 1.2;    ///< m
  double home_position_tolerance = 0.1;  ///< m, return-to-home success
  double home_yaw_tolerance_deg = 5.0;   ///< deg
  double goal_tolerance = 0.25;          ///< m
  double cruise_speed = 0.5;             ///< m/s

  template <class V>
  void visit(V& v) {
    v("personal_space", personal_space, "gap under which the robot is in a person's personal space, m");
    v("social_space", social_space, "gap under which the robot is in a person's social space, m");
    v("home_position_tolerance", home_position_tolerance, "return-to-home success: position error, m");
    v("home_yaw_tolerance_deg", home_yaw_tolerance_deg, "return-to-home success: heading error, deg");
    v("goal_tolerance", goal_tolerance, "navigation success: distance to the goal, m");
    v("cruise_speed", cruise_speed,
      "a person's lowest speed counts from the first time they walk this fast until they arrive, m/s");
  }
};

struct PersonSample {
  std::int32_t id = 0;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double speed = 0.0;       ///< m/s
  bool present = false;     ///< in the scene
  bool walking = false;     ///< started and not yet arrived
  double clearance = 0.0;   ///< footprint-to-person gap, m (+inf without a robot)
};

struct TraceSample {
  Time t = 0.0;
  Pose2 robot;
  std::vector<PersonSample> people;  ///< the same people in the same order in every sample
  /// Footprint-to-wall gap, m (+inf without a map or a robot).
  double static_clearance = std::numeric_limits<double>::infinity();
};

struct PersonOutcome {
  std::int32_t id = 0;
  std::optional<Time> arrival_time;  ///< reached the goal (or the replay ended)
};

struct RunTraces {
  std::vector<TraceSample> run;             ///< the closed-loop run
  std::vector<TraceSample> counterfactual;  ///< same scenario and seed, robot removed
  std::vector<PersonOutcome> run_outcomes, counterfactual_outcomes;
  std::size_t collisions = 0;
  Task task;                                ///< the robot's task at the start
  std::vector<behavior::Transition> transitions;  ///< empty for controllers without a behaviour
};

/// summary.json's "metrics" object (keys documented in docs/benchmark.md). Throws
/// std::invalid_argument when the counterfactual's people do not match the run's.
nlohmann::json compute_metrics(const RunTraces& traces, const MetricsConfig& config = {});

/// Largest distance from a point of `path` to the polyline `reference`, m (0 for an empty path,
/// +inf for an empty reference): how far a person was pushed off the way they would have taken.
double path_deviation(const std::vector<Eigen::Vector2d>& path, const std::vector<Eigen::Vector2d>& reference);

}  // namespace stepaside::eval
