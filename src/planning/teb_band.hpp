#pragma once
// One timed elastic band (Roesmann et al.; teb_local_planner's TimedElasticBand): poses from the
// robot to the goal with a time step between each pair, optimised as sparse nonlinear least
// squares (Ceres, Levenberg-Marquardt) for time, velocity and acceleration limits, kinematics,
// static obstacles, predicted people at each pose's own time stamp and via-points of the global
// path. A cycle alternates band resizing around dt_ref with a few solver iterations, raising the
// obstacle weights each round (TEB optimizeTEB). The first pose (the robot) and the last (the
// goal) are fixed. TimedElasticBand runs several of these in distinct homotopy classes.

#include <array>
#include <span>
#include <vector>

#include "core/command.hpp"
#include "core/occupancy_grid.hpp"
#include "core/pose.hpp"
#include "core/time.hpp"
#include "planning/teb_config.hpp"
#include "planning/teb_obstacle_term.hpp"
#include "planning/teb_people.hpp"
#include "planning/teb_terms.hpp"

namespace stepaside::planning {

/// What a band is optimised around; only read during the call that gets it.
struct TebScene {
  Time now = 0.0;                        ///< time of the band's first pose
  const DistanceField* field = nullptr;  ///< static obstacles; nullptr: free space
  std::span<const PredictedPerson> people;  ///< each usable()
  std::span<const Eigen::Vector2d> via_points;
};

/// Parses TebConfig::kinematics; throws std::invalid_argument on an unknown name.
teb::Kinematics kinematics_of(const std::string& name);

class TebBand {
 public:
  TebBand(const TebConfig& config, teb::Kinematics model);

  /// A new band from `start` through the map points `corners` to `goal`, poses about
  /// max_vel_x * dt_ref apart, with time steps slow enough for every velocity limit and for
  /// every acceleration limit from `velocity` (body frame) at the start to rest at the goal, so
  /// that the solver starts from a feasible timing. The differential band turns on the spot to
  /// face its way first and to the goal heading last (TEB's initialisation); the
  /// omnidirectional one turns evenly along the way.
  void initialise(const Pose2& start, const Command& velocity, const Pose2& goal,
                  std::span<const Eigen::Vector2d> corners);
  /// Drops the poses the robot has passed and moves the ends to the new start and goal.
  void prune(const Pose2& start, const Pose2& goal);
  /// no_outer_iterations rounds of resize and no_inner_iterations solver steps from the robot
  /// moving at `velocity`. False if the solver reports an unusable solution or the band is no
  /// longer finite.
  bool optimise(const Command& velocity, const TebScene& scene);
  /// The last optimise() moved nothing: in every round the solver rejected every step it tried
  /// (no lower cost, no convergence). The band is then the warm start, pruned and resized.
  bool stalled() const { return stalled_; }

  bool empty() const { return poses_.empty(); }
  int size() const { return static_cast<int>(poses_.size()); }
  Pose2 pose(int i) const { return {poses_[i][0], poses_[i][1], poses_[i][2]}; }
  /// Pose i as the optimiser holds it: (x, y, theta).
  Eigen::Vector3d pose_vector(int i) const { return {poses_[i][0], poses_[i][1], poses_[i][2]}; }
  /// Time from pose i to pose i + 1, s.
  double time_step(int i) const { return dts_[i]; }
  /// Time of pose i after the first, s.
  double time_of(int i) const;
  double total_time() const;
  /// Body-frame velocity over segment i (differential: vy = 0, vx signed along the heading).
  Command segment_velocity(int i) const;
  /// The band's velocity t after its first pose: each segment's velocity held at the middle of
  /// its time step, linear in between, the first (last) segment's before (after) them.
  Command velocity_at(double t) const;
  teb::Kinematics model() const { return model_; }

 private:
  /// Lengthens time steps until the band respects every velocity and acceleration limit.
  void fit_time_steps(const Command& velocity);
  /// Inserts or removes poses until every time step is within dt_ref +- dt_hysteresis.
  void resize();
  bool solve(const Command& velocity, const TebScene& scene, double obstacle_multiplier);

  TebConfig config_;
  teb::Kinematics model_;
  teb::Footprint footprint_;
  teb::Limits velocity_limits_, acceleration_limits_;
  std::vector<std::array<double, 3>> poses_;  ///< x, y, theta: Ceres parameter blocks
  std::vector<double> dts_;
  bool stalled_ = false;
};

}  // namespace stepaside::planning
