#pragma once
// The `orca` controller (issue 7): ORCA (orca.hpp) toward a goal, for the quadruped. Takes what
// the Pipeline's motion stage has (the robot's pose and measured body-frame velocity, the goal,
// the static costmap's distance field and the predicted people) and returns a body-frame
// command. One plan() per control period:
//
//   1. the preferred velocity points at the goal at max_speed, slowing linearly within
//      goal_slowdown_distance (zero at the goal, where ORCA still steps aside for people);
//   2. static obstacles: the occupied cells of the field's grid within reach, reduced to the
//      nearest one per angular sector (obstacle_sectors), each a disc of half a cell diagonal;
//   3. the robot's body-frame limits (TebConfig max_vel_x, max_vel_x_backwards, max_vel_y)
//      become four hard half-planes in the map frame, so the program only picks velocities the
//      base may be commanded;
//   4. ORCA's velocity, in the body frame, with the yaw rate turning toward the goal (its
//      direction when farther than face_goal_distance, its heading closer: the quadruped walks
//      sideways meanwhile), each axis then within the acceleration limits of one
//      control_period from the measured velocity, as the TEB's command is.
//
// Stateless: every call stands alone, so time cannot go backwards for it. Bad input never
// throws: a pose, goal or velocity that is not finite brakes (or stops) and says so.

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/command.hpp"
#include "core/occupancy_grid.hpp"
#include "core/pose.hpp"
#include "planning/orca.hpp"
#include "planning/teb_config.hpp"
#include "prediction/predicted_person.hpp"

namespace stepaside::planning {

struct OrcaRequest {
  Pose2 start;       ///< robot pose, map frame
  Command velocity;  ///< measured body-frame velocity of the robot
  Pose2 goal;        ///< map frame
  const DistanceField* field = nullptr;  ///< static obstacles (nullptr: free space)
  std::span<const prediction::PredictedPerson> people;  ///< position and velocity now, map frame
};

struct OrcaPlan {
  enum class Status {
    kOk,              ///< ORCA's velocity toward the goal
    kLeastViolating,  ///< no velocity met every constraint: the least-violating one
    kGoalReached,     ///< within the goal tolerances (still stepping aside for people)
    kInvalidInput,    ///< non-finite start, goal or velocity: braking (or zero)
  };
  Status status = Status::kInvalidInput;
  Command command;   ///< body frame, for the next control_period
  std::string message;  ///< why, when not kOk
  Eigen::Vector2d preferred_velocity = Eigen::Vector2d::Zero();  ///< map frame, m/s
  std::vector<Eigen::Vector2d> obstacles;  ///< the obstacle points used, map frame
  OrcaResult orca;   ///< the velocity selection, with its constraints and diagnostics

  bool ok() const { return status == Status::kOk || status == Status::kGoalReached; }
};

std::string_view to_string(OrcaPlan::Status status);

class OrcaPlanner {
 public:
  /// `limits` supplies the velocity and acceleration limits, control_period and the goal
  /// tolerances. Throws std::invalid_argument for configs that cannot work (see Orca, and
  /// obstacle_sectors < 1, a non-positive slowdown distance, a negative face distance or gain,
  /// non-positive limits or control period).
  explicit OrcaPlanner(const OrcaConfig& config = {}, const TebConfig& limits = {});

  /// One control cycle. Never throws on bad input: the status says what happened.
  OrcaPlan plan(const OrcaRequest& request) const;

  const OrcaConfig& config() const { return orca_.config(); }

 private:
  /// The nearest occupied cell centre in each sector within `range` of `robot`.
  std::vector<Eigen::Vector2d> obstacle_points(const DistanceField& field, const Eigen::Vector2d& robot,
                                               double range) const;
  /// The body-frame velocity box at heading `yaw`, as map-frame half-planes.
  std::vector<HalfPlane> velocity_limits(double yaw) const;
  /// From `velocity` toward `target`, each axis within its acceleration limit for one period.
  Command within_acceleration(const Command& velocity, const Command& target) const;

  Orca orca_;
  TebConfig limits_;
};

}  // namespace stepaside::planning
