#pragma once
// The local planner of the paper (section IV-C): a Timed Elastic Band (teb_local_planner) that
// drives the robot to its avoidance point or along the global path, here with the relaxed
// front-back constraint: with kinematics "omnidirectional" the band may walk backward or
// sideways within their own limits at no extra cost, so a quadruped retreats without turning
// around first. "differential" is the standard TEB for comparison.
//
// Each plan() is one control cycle:
//   1. the previous band, pruned to the robot's pose (warm start), or a new one along the path;
//   2. optimised (TebBand: no_outer_iterations x no_inner_iterations);
//   3. if it comes close to an obstacle or person, new bands passing that one on its other
//      side(s) are optimised too (homotopy_detours), and the cheapest feasible band wins, the
//      current one keeping its place unless beaten by selection_cost_hysteresis;
//   4. a band is feasible when its first feasibility_check_no_poses poses (and the midpoints
//      between them) clear static obstacles and the predicted people;
//   5. the command for the next control period is the chosen band's velocity command_lead (the
//      base's lag) after the middle of that period, so that the lagging base moves as the band
//      does, within the velocity limits and an acceleration limit's step from the last command.
//      While the base speeds up toward that command the band starts at it too, not at the
//      measured velocity, which lags it (TebConfig::start_from_command). With
//      no feasible band the band is dropped and the robot brakes to a stop within its limits,
//      unless a person is predicted to come near: then it takes the escape velocity that keeps
//      it farthest from them (escape_velocity.hpp).

#include <span>
#include <string>
#include <string_view>

#include "planning/teb_band.hpp"

namespace stepaside::planning {

struct TebRequest {
  Time now = 0.0;  ///< time of `start`; must not go backward between calls
  Pose2 start;     ///< robot pose, map frame
  Command velocity;  ///< measured body-frame velocity of the robot
  Pose2 goal;
  const DistanceField* field = nullptr;      ///< static obstacles (nullptr: free space)
  std::span<const Eigen::Vector2d> path;     ///< optional global path from the robot to the goal
  std::span<const PredictedPerson> people;   ///< predictions; unusable() ones are skipped
};

struct TebResult {
  enum class Status {
    kOk,
    kGoalReached,     ///< within the goal tolerances: braking to a stop
    kInvalidInput,    ///< non-finite start, goal, velocity or time: braking (or zero)
    kTimeWentBackwards,  ///< now before the previous call's: warm start dropped, braking
    kNoFeasibleBand,  ///< every band failed the solver or the feasibility check: braking
    kEscaping,        ///< no feasible band, but someone is coming: the escape velocity instead
  };
  Status status = Status::kInvalidInput;
  Command command;          ///< body frame, for the next control_period
  std::string message;      ///< why, when not kOk
  int candidates = 0;       ///< bands optimised this cycle
  int skipped_people = 0;   ///< predictions rejected as unusable
  /// The warm start was dropped for a fresh band that was cheaper (selection cost, with
  /// selection_cost_hysteresis) before either was optimised.
  bool reinitialised = false;
  /// The solver moved nothing of the chosen band this cycle (TebBand::stalled): its command
  /// comes from last cycle's poses.
  bool stalled = false;

  bool ok() const { return status == Status::kOk; }
};

std::string_view to_string(TebResult::Status status);

class TimedElasticBand {
 public:
  /// Throws std::invalid_argument on an unknown kinematics name.
  explicit TimedElasticBand(const TebConfig& config = {});

  /// One control cycle. Never throws on bad input: the status says what happened.
  TebResult plan(const TebRequest& request);

  /// The band the last plan() chose; nullptr before any and after a fallback.
  const TebBand* band() const { return band_ ? &*band_ : nullptr; }
  /// Drops the band and the command history (after a stop, the next command ramps from the
  /// measured velocity again).
  void clear() {
    band_.reset();
    last_command_.reset();
  }
  const TebConfig& config() const { return config_; }

 private:
  /// Closest clearance margin of a band and where: see the .cpp.
  struct Approach;
  Approach closest_approach(const TebBand& band, const TebScene& scene) const;
  /// Margin of a point above min_obstacle_dist / min_person_dist at time t (people at t).
  double margin(const Eigen::Vector2d& p, Time t, const TebScene& scene) const;
  bool feasible(const TebBand& band, const TebScene& scene) const;
  /// Total time plus selection_obst_cost_scale times the squared clearance violations.
  double selection_cost(const TebBand& band, const TebScene& scene) const;
  /// Where the band's velocity starts: see TebConfig::start_from_command.
  Command band_start_velocity(const Command& measured) const;
  /// The band's velocity command_lead after the middle of the control period, within the
  /// velocity limits and an acceleration limit's step of `previous` (the last command, else the
  /// measured velocity).
  Command command_from(const TebBand& band, const Command& previous) const;
  /// From `previous` toward zero as fast as the acceleration limits allow in one period.
  Command braking(const Command& previous) const;

  TebConfig config_;
  teb::Kinematics model_;
  teb::Footprint footprint_;
  std::optional<TebBand> band_;
  std::optional<Time> last_now_;
  /// The command of the last plan(). Its change, not the change from the measured velocity, is
  /// what the acceleration limits bound: a base lags its command (the Go1 by ~0.2 s), and a
  /// step bounded from the lagging measurement got about 40 % of the limit, so the robot took
  /// 2 s to stop from 0.8 m/s instead of 0.8 s.
  std::optional<Command> last_command_;
};

}  // namespace stepaside::planning
