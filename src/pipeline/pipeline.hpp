#pragma once
// The paper's system as one object (docs/architecture.md, "One control cycle"): sensor data
// in, a velocity command and full diagnostics out. The simulator loop, offline replay and the
// ROS 2 node all drive it the same way:
//
//   pipeline::Pipeline p(config, &known_map);
//   p.set_task(Task::go_to(goal), t0);
//   every sensor message:  p.push_imu(s) / p.push_points(frame) / p.push_odometry(o) / p.push_people(t, people)
//   every control period:  Command cmd = p.step(t);  const CycleDiagnostics& d = p.diagnostics();
//
// One step() runs, in order: the people's tracks -> Predictor (EKF per track) -> ConflictRisk
// against the robot's future -> (on risk) LocalCostmap + PotentialField (eq. 5-7) +
// AvoidancePointSelector (eq. 8) -> ConflictManager (what to drive to) -> GlobalPlanner (when
// navigating) -> TimedElasticBand -> the command. A stale stream needed by the configured
// perception mode, or no pose yet, stops the robot (zero command) and says why.
//
// Algorithms never learn which front end feeds them; everything arrives through the push_*
// calls, stamped in the front end's clock.

#include <memory>
#include <optional>
#include <span>
#include <unordered_map>
#include <vector>

#include "behavior/conflict_manager.hpp"
#include "core/imu_sample.hpp"
#include "core/occupancy_grid.hpp"
#include "core/point_frame.hpp"
#include "core/task.hpp"
#include "pipeline/diagnostics.hpp"
#include "pipeline/perception_front_end.hpp"
#include "pipeline/pipeline_config.hpp"
#include "pipeline/sensor_watchdog.hpp"
#include "planning/orca_planner.hpp"
#include "planning/timed_elastic_band.hpp"

namespace stepaside::pipeline {

class Pipeline {
 public:
  /// `known_map` (may be null: open floor) is copied. Throws std::invalid_argument for a config
  /// that cannot work.
  explicit Pipeline(const PipelineConfig& config = {}, const OccupancyGrid* known_map = nullptr);
  ~Pipeline();

  void set_task(const Task& task, Time t);

  /// Where the robot starts in the known map's frame (full perception's odometry starts there;
  /// without it the odometry's static initialisation puts the map frame at the start pose).
  void set_initial_pose(const Pose3& T_map_base, Time t);

  void push_imu(const ImuSample& sample);
  void push_points(const PointFrame& frame);
  void push_odometry(const OdometrySample& odometry);
  /// Every person seen at t (a person missing for track_timeout is forgotten).
  void push_people(Time t, std::span<const ObservedPerson> people);

  /// One control cycle at t; returns the command for the next control period.
  Command step(Time t);

  const CycleDiagnostics& diagnostics() const { return diagnostics_; }
  const behavior::ConflictManager& behavior() const { return behavior_; }
  /// The front end `config.perception` chose, as of the last cycle (its points, pose, timings).
  const PerceptionFrontEnd& perception() const { return *perception_; }
  /// The local map of the last cycle (its people swept in only when the avoidance stage ran)
  /// and the field of the last cycle in which the avoidance stage ran.
  const planning::LocalCostmap& local_costmap() const { return local_costmap_; }
  const planning::PotentialField& potential_field() const { return field_; }
  const PipelineConfig& config() const { return config_; }

 private:
  void feed(const char* stream, Time t);
  void update_tracks(Time t);
  std::vector<StampedPose> robot_future(Time t, const Pose2& robot) const;
  /// The way from `robot` to the goal: the detour's lane if given, else along the global path
  /// (from its segment nearest the robot), or straight to the goal without one.
  std::vector<Eigen::Vector2d> course_route(const Eigen::Vector2d& robot, const std::optional<Detour>& detour) const;
  /// A route laid out at nominal_speed over the prediction horizon.
  std::vector<StampedPose> lay_out(Time t, const Pose2& robot, std::span<const Eigen::Vector2d> route) const;
  /// While yielding on a navigation task with the course in force not clear: the interrupted
  /// course if it is clear, else the clear detour with the most clearance (resume_courses.hpp);
  /// else no change.
  void choose_course(Time t, const Pose2& robot, std::span<const prediction::TrackId> ids, bool in_force_clear);
  /// ConflictRisk::clearance of the course (the detour, or the interrupted course if none).
  double course_clearance(Time t, const Pose2& robot, std::span<const prediction::TrackId> ids,
                          const std::optional<Detour>& detour) const;
  void select_avoidance_point(const Pose2& robot, std::span<const prediction::PredictedPerson> people,
                              behavior::BehaviorInput& input);
  /// Replans the global path from the robot for a new goal, every replan_period, and when
  /// `now`.
  void update_global_path(Time t, const Pose2& robot, const Pose2& goal, bool now);
  /// `resumed`: the behaviour has just left AVOIDING.
  Command plan_motion(Time t, const Pose2& robot, const behavior::BehaviorDecision& decision, bool resumed,
                      std::span<const prediction::TrackId> ids);
  /// The orca strategy's motion stage: ORCA toward the TEB's would-be goal (the local goal).
  Command orca_motion(Time t, const planning::TebRequest& request, std::span<const prediction::TrackId> ids);
  void record_came_from(const Pose2& robot);

  PipelineConfig config_;
  std::optional<OccupancyGrid> known_map_;
  std::unique_ptr<PerceptionFrontEnd> perception_;
  SensorWatchdog watchdog_;

  prediction::Predictor predictor_;
  prediction::ConflictRisk risk_;
  // One map per cycle: its static layer is the TEB's obstacle field, and the avoidance stage
  // adds the people (the static distance transform is computed once).
  planning::LocalCostmap local_costmap_;
  planning::PotentialField field_;
  planning::AvoidancePointSelector selector_;
  std::unique_ptr<planning::GlobalPlanner> global_planner_;
  planning::TimedElasticBand teb_;
  planning::OrcaPlanner orca_;
  behavior::ConflictManager behavior_;
  bool proactive_;

  std::unordered_map<prediction::TrackId, Time> last_seen_;
  std::optional<Time> first_pose_time_;  ///< the first cycle with a pose (perception_warm_up)
  std::vector<Eigen::Vector2d> came_from_;
  std::optional<Eigen::Vector2d> previous_avoidance_point_;
  std::optional<planning::AvoidanceGoal> previous_field_goal_;  ///< x_g of the last cycle, same encounter

  std::vector<Eigen::Vector2d> global_path_;
  std::optional<Detour> detour_;  ///< the lane the course follows (resume_courses.hpp)
  std::vector<Eigen::Vector2d> local_path_;  ///< the global path from the robot to the local goal
  std::optional<Eigen::Vector2d> global_goal_;
  Time global_path_time_ = 0.0;

  CycleDiagnostics diagnostics_;
};

}  // namespace stepaside::pipeline
