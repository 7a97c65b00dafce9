#pragma once
// `stepaside eval retreat`: the paper's claim for its relaxed front-back TEB (section IV-C) as an
// experiment. The robot stands in a corridor facing a person who walks toward it; at t = 0 it
// retreats retreat_distance straight back along the corridor, planned by the TimedElasticBand
// with the relaxed (omnidirectional) model and, in a second run of the same scene, with the
// standard (differential) one, in the simulator with its lagged, limited quadruped base. The
// planner sees the true robot pose and velocity and the people as constant-velocity
// predictions from their true state, so what differs between the runs is the planner alone.
//
// retreat.json:
//   {"scenario": {...the setup...},
//    "relaxed":  {"time_to_clear_s", "min_clearance_m", "max_heading_change_rad", "collisions",
//                 "cleared", "planner_failures"},
//    "standard": {...the same...}}
// time_to_clear_s: from the start until the robot is within clear_tolerance of the retreat
// point (null if it never is within the duration). min_clearance_m: the smallest gap between the
// robot's footprint and the person's disc over the whole run.

#include <nlohmann/json.hpp>

#include <filesystem>

#include "planning/teb_config.hpp"

namespace stepaside::eval {

struct RetreatEvalConfig {
  double corridor_width = 2.2;     ///< m, as the paper's corridor scenario (corridor_single)
  double corridor_length = 16.0;   ///< m, from 4 m behind the robot
  double retreat_distance = 2.0;   ///< m straight back
  double person_start = 6.0;       ///< m ahead of the robot, on the corridor's centre line
  double person_stop = 1.6;        ///< m ahead of the robot, where the walker stops (a scripted person)
  double person_speed = 1.2;       ///< m/s
  double clear_tolerance = 0.2;    ///< m from the retreat point that counts as cleared (TEB xy_goal_tolerance)
  double duration = 15.0;          ///< s per run
  double prediction_horizon = 3.0; ///< s of constant-velocity prediction given to the planner
  /// Standard deviation of the prediction's position at 1 s, growing linearly with time, m.
  double prediction_sigma_per_s = 0.2;
  planning::TebConfig teb;         ///< both runs; only `kinematics` differs

  template <class V>
  void visit(V& v) {
    v("corridor_width", corridor_width, "corridor width, m");
    v("corridor_length", corridor_length, "corridor length, m");
    v("retreat_distance", retreat_distance, "how far the robot retreats straight back, m");
    v("person_start", person_start, "distance ahead of the robot where the person starts, m");
    v("person_stop", person_stop, "distance ahead of the robot where the person stops, m");
    v("person_speed", person_speed, "walking speed of the person, m/s");
    v("clear_tolerance", clear_tolerance, "distance to the retreat point that counts as cleared, m");
    v("duration", duration, "simulated time per run, s");
    v("prediction_horizon", prediction_horizon, "constant-velocity prediction horizon for the planner, s");
    v("prediction_sigma_per_s", prediction_sigma_per_s, "prediction standard deviation growth, m/s");
    v("teb", teb, "the planner of both runs (kinematics is set per run)");
  }
};

struct RetreatEvalResult {
  nlohmann::json summary;  ///< what retreat.json holds
  std::filesystem::path summary_path;
};

/// Runs both models and writes out_dir/retreat.json (creating out_dir). Throws
/// std::runtime_error if the file cannot be written.
RetreatEvalResult run_retreat_eval(const RetreatEvalConfig& config, const std::filesystem::path& out_dir);

}  // namespace stepaside::eval
