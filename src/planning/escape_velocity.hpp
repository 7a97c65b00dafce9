#pragma once
// The local planner's last resort: what to do when no band is feasible (TimedElasticBand).
//
// teb_local_planner brakes to a stop there. With a person predicted to walk through the place
// where the robot stands, that leaves the robot in their way: in the suite's crowd_replay every
// contact of the proactive robot came after the band had turned infeasible and the robot had
// stopped, with the person 1.5 m away and still coming (recorded people cannot react).
//
// So when braking would let a predicted person's mean come within min_person_dist of the
// robot's centre during escape_horizon, constant body-frame velocities in escape_directions
// directions, at half and full speed within the velocity limits, are rolled out for that long
// from the last command under the acceleration limits. Each is scored by the nearest person's
// distance over the rollout, counted up to person_inflation_dist (beyond that is far enough,
// and the slowest escape that gets there wins). The best escape is taken when it scores at
// least escape_min_gain above braking; else the robot brakes. A rollout stops where its next
// step would take a footprint circle closer to a static obstacle than
// feasibility_min_obstacle_dist (or, already closer at the start, any closer still), and a
// velocity whose first step does so is not taken.

#include <span>

#include "core/command.hpp"
#include "core/occupancy_grid.hpp"
#include "core/pose.hpp"
#include "core/time.hpp"
#include "planning/teb_config.hpp"
#include "planning/teb_people.hpp"
#include "planning/teb_terms.hpp"

namespace stepaside::planning {

struct EscapeRequest {
  Time now = 0.0;
  Pose2 start;                               ///< robot pose, map frame
  Command previous;                          ///< the last command (body frame)
  const DistanceField* field = nullptr;      ///< static obstacles (nullptr: free space)
  std::span<const PredictedPerson> people;   ///< usable() predictions only
};

struct Escape {
  bool escaping = false;      ///< false: braking is as good, or nobody comes within min_person_dist
  Command command;            ///< for the next control period: the escape's, else braking
  double clearance = 0.0;     ///< m, the chosen motion's nearest predicted person over the horizon (+inf: nobody)
  double braking_clearance = 0.0;  ///< m, the same when braking
};

/// Chooses between braking and the best escape (file comment); the limits, control period and
/// escape_* settings come from `config`, the directions allowed from `model`.
Escape escape_velocity(const EscapeRequest& request, const TebConfig& config, teb::Kinematics model);

}  // namespace stepaside::planning
