#pragma once
// Every tunable of the Pipeline, one struct per stage (each documented in its own header).

#include <string>

#include "behavior/conflict_manager.hpp"
#include "lio/lio_config.hpp"
#include "perception/dynamic_object_detector.hpp"
#include "perception/tracker.hpp"
#include "planning/avoidance_heading.hpp"
#include "planning/avoidance_point_selector.hpp"
#include "planning/global_planner.hpp"
#include "planning/local_costmap.hpp"
#include "planning/orca_config.hpp"
#include "planning/potential_field.hpp"
#include "planning/teb_config.hpp"
#include "prediction/along_walls.hpp"
#include "prediction/conflict_risk.hpp"
#include "prediction/predictor.hpp"
#include "pipeline/resume_courses.hpp"

namespace stepaside::pipeline {

struct PipelineConfig {
  /// "truth": people and the robot pose come from the front end (push_people, push_odometry),
  /// which separates planning from perception errors. The LiDAR frames still give the static
  /// obstacles (their ground-truth labels say which points are static). "full": LiDAR and IMU
  /// only (FullPerception: the odometry, the free-space test and the tracker).
  std::string perception = "truth";
  /// "proactive": the paper's method (risk -> avoidance point -> resume). "conventional": the
  /// usual goal-driven robot: it plans to its task's pose and treats people as predicted
  /// obstacles of the local planner, never yielding on purpose (the paper's Fig. 7 baseline);
  /// its TEB brakes when no band is feasible, as teb_local_planner does (teb.escape_horizon
  /// applies to the proactive strategy only).
  /// "orca": reciprocal velocity obstacles toward the local goal instead of the TEB (the
  /// social-navigation literature's baseline), never yielding on purpose either.
  std::string strategy = "proactive";
  double sensor_timeout = 0.3;   ///< s
  /// The robot stands for this long from its first pose. Full perception needs it while the
  /// free-space test learns which space is free (a voxel is ever-free after
  /// detector.ever_free.burn_in_period frames, and the MID360's rosette takes several frames
  /// to cover its field of view). Driving off at once, the robot walked blind: in crowd_replay
  /// people 8 m away at the start were first tracked 1.3-3.0 s later, 2-6 m away, and 7 of 60
  /// runs ended in contact with them. (On a real robot the odometry's static start does the
  /// same; a given initial pose skips it.) Truth perception stands as long, so that the two
  /// modes set off together and meet people in the same places: their figures then differ by
  /// what perception gets wrong, not by when the robot started. 0: no wait.
  double perception_warm_up = 2.0;  ///< s
  double track_timeout = 0.5;    ///< s
  double replan_period = 2.0;    ///< s
  double nominal_speed = 0.8;    ///< m/s
  double came_from_length = 3.0; ///< m
  double local_goal_distance = 3.0; ///< m
  /// Within this distance of a go-to task's goal, x_g of equation 6 is the goal itself (the
  /// paper's "the robot's navigation target") instead of the side step that
  /// potential_field.goal places beside the people's paths: near its goal the robot yields as
  /// close to it as the people leave room for, and has less way to make up once they have
  /// passed. In crowd_replay the goal lies 1-1.3 m from a lane that people walk every 3 s.
  /// Yielding beside their path, the robot waited 1.1-2.2 m short of the goal at the end, the
  /// next walker always within the horizon before it could get there: 5 of the 6 runs of 40
  /// (20 seeds, each perception) that missed the goal. With 3 m, 4 miss; the lowest clearance
  /// is the same, and so is every run of the other scenarios (their encounters are farther from
  /// their goals). 2 m left out a robot that began to yield 2.2 m short (full perception, bench
  /// seed 4). 0: never.
  double final_approach_distance = 3.0;  ///< m

  lio::LioConfig lio;
  perception::DetectorConfig detector;
  perception::TrackerConfig tracking;
  prediction::PredictorConfig prediction;
  prediction::ConflictRiskConfig risk;
  prediction::AlongWallsConfig along_walls;
  planning::LocalCostmapConfig costmap;
  planning::PotentialFieldConfig potential_field;
  planning::AvoidancePointConfig avoidance_point;
  planning::AvoidanceHeadingConfig avoidance_heading;
  planning::GlobalPlannerConfig global_planner;
  planning::TebConfig teb;
  planning::OrcaConfig orca;
  behavior::ConflictManagerConfig behavior;
  ResumeCourseConfig resume;

  template <class V>
  void visit(V& v) {
    v("perception", perception,
      "where people and the pose come from: truth (the front end's ground truth) or full (LiDAR and IMU "
      "only: LIO, dynamic points, tracks; see perception_front_end.hpp)");
    v("strategy", strategy,
      "proactive (yield, then resume), conventional (TEB driving for the task's pose) or orca (ORCA toward it)");
    v("sensor_timeout", sensor_timeout, "silence of a needed stream after which the robot stops, s");
    v("perception_warm_up", perception_warm_up,
      "the robot stands this long from its first pose (full perception: while the free-space test learns; truth "
      "perception as long, so that both set off together), s");
    v("track_timeout", track_timeout, "a track not observed for this long is dropped, s");
    v("replan_period", replan_period, "the global path is replanned at least this often while navigating, s");
    v("nominal_speed", nominal_speed,
      "speed at which the robot's future is laid along its global path for the conflict test, m/s");
    v("came_from_length", came_from_length,
      "length of the robot's recent path kept for the avoidance fallback (retreat the way it came), m");
    v("local_goal_distance", local_goal_distance,
      "while navigating, the local planner drives to the point this far along the global path, m");
    v("final_approach_distance", final_approach_distance,
      "within this distance of a go-to goal, the avoidance stage's attractive goal x_g (equation 6) is the goal "
      "itself, not the side step beside the people's paths (0: never), m");
    v("lio", lio, "LiDAR-inertial odometry (extrinsics are also used to place LiDAR points)");
    v("detector", detector, "TSDF map, free-space test and clustering");
    v("tracking", tracking, "full perception: clusters to tracks (equation 4)");
    v("prediction", prediction, "per-person EKF and horizon");
    v("risk", risk, "conflict risk test");
    v("along_walls", along_walls, "the avoidance stage's prior that people beside a wall of the known map walk along it");
    v("costmap", costmap, "fused local map");
    v("potential_field", potential_field, "potential field, equations 5-7");
    v("avoidance_point", avoidance_point, "avoidance-point sampling and Q(x), equation 8");
    v("avoidance_heading", avoidance_heading, "the heading the robot takes at the avoidance point");
    v("global_planner", global_planner, "A* on the known map");
    v("teb", teb, "Timed Elastic Band local planner (its limits also bound the orca strategy)");
    v("orca", orca, "ORCA, the orca strategy's local planner");
    v("behavior", behavior, "the conflict state machine");
    v("resume", resume, "the detours tested for resuming a navigation task (resume_courses.hpp)");
  }
};

/// Throws std::invalid_argument naming the field for values the pipeline cannot work with
/// (the stages check their own structs when constructed).
void validate(const PipelineConfig& config);

}  // namespace stepaside::pipeline
