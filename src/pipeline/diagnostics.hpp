#pragma once
// What one Pipeline cycle decided and why: everything the run report, the MCAP log and the
// benchmark read. Plain values, copied out of the stages.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "behavior/conflict_manager.hpp"
#include "core/command.hpp"
#include "core/pose.hpp"
#include "pipeline/resume_courses.hpp"
#include "planning/avoidance_point_selector.hpp"
#include "planning/potential_field_goal.hpp"
#include "prediction/conflict_risk.hpp"

namespace stepaside::pipeline {

struct TrackDiagnostics {
  prediction::TrackId id = 0;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  ///< filtered, now, m
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();  ///< m/s
  std::vector<perception::PositionPrediction> horizon;  ///< the predicted path with covariance
  std::optional<prediction::TrackConflict> conflict;    ///< the risk test's view of it
};

/// Wall-clock time of each stage in this cycle, ms.
struct StageTimings {
  double odometry = 0.0, perception = 0.0, prediction = 0.0, avoidance = 0.0, planning = 0.0, total = 0.0;
};

struct CycleDiagnostics {
  Time t = 0.0;
  Pose2 robot;
  Command command;
  std::string stop_reason;  ///< non-empty when the command is a safety stop (stale sensor, no pose)
  behavior::State state = behavior::State::kIdle;
  std::optional<Pose2> target;  ///< what the local planner drove to

  std::vector<TrackDiagnostics> tracks;
  /// The robot's future the conflict test judged (Pipeline::robot_future): its pose when idle,
  /// its course when navigating, and while it yields the course it would resume on.
  std::vector<StampedPose> robot_future;
  bool risk = false;
  std::optional<double> time_to_conflict;  ///< s, of the most urgent risky track

  /// The avoidance stage ran this cycle (risk, or still avoiding): its candidates and choice.
  std::optional<planning::AvoidanceChoice> avoidance;
  /// x_g of equation 6 and the rule that placed it (potential_field_goal.hpp), when it ran.
  planning::AvoidanceGoal field_goal;

  std::vector<Eigen::Vector2d> global_path;
  /// The detour the course goes through (resume_courses.hpp), when one is in force.
  std::optional<Detour> detour;
  std::vector<Pose2> band;         ///< the chosen band's poses
  std::string planner_status;
  std::string planner_message;

  StageTimings timings;
};

/// The behaviour state as the node publishes it: "AVOIDING", or "IDLE: stopped: lidar stale ...".
inline std::string state_text(behavior::State state, std::string_view stop_reason) {
  std::string s = behavior::to_string(state);
  if (!stop_reason.empty()) (s += ": stopped: ") += stop_reason;
  return s;
}

}  // namespace stepaside::pipeline
