#pragma once
// `stepaside eval lio`: runs a scenario live in the simulator with one odometry in the loop
// (the scenario's controller walks on ground truth, so both odometries see the same sensor data
// for a seed) and scores it against the true trajectory. Writes lio.json and report.html.
//
// The odometry is started at the true initial pose (the robot works in a known map) and gets
// the scenario's sensor extrinsics, IMU unit and IMU ranges, as a robot's config would give it.
//
// Metrics (lio.json):
//   ate_rmse_m           RMS base position error at the frame ends, no alignment (the map frame
//                        is the world frame)
//   rpe_trans_m_per_10m  mean translation error of the relative pose over every stretch of 10 m
//                        of true path (null if the path is shorter)
//   rpe_rot_deg_per_10m  ... its rotation error, deg
//   max_error_m          largest base position error at a frame end
//   deskew_error_m       mean distance of each output point from where it truly was, both taken
//                        relative to the frame-end base pose (the estimated pose for the output
//                        point, the true pose for the truth: the measured point placed with the
//                        true LiDAR pose at its own time). The frame-end pose error cancels, so
//                        this is the in-frame motion compensation error alone, not the drift.
//   ms_per_frame_median, ms_per_frame_p99
//                        CPU time (of the thread) of push_frame plus the period's push_imu
//                        calls: on a shared machine, wall time would count the others too
//   output_rate_hz       the effective odometry rate: poses in the frames' high-rate
//                        trajectories (OdometryFrame::trajectory) per second of the time they
//                        span (null with fewer than two); trajectory_samples is their count
//   prior_map, prior_map_points, map_points_at_start
//                        the --prior-map source (null for none), how many points it gave, and
//                        how many the odometry's map held before the first frame (after its
//                        own downsampling): 0 without a prior map
// plus scenario, odometry, frames, divergences and the odometry's input counters.

#include <nlohmann/json.hpp>

#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "lio/lio_config.hpp"
#include "sim/scenario.hpp"

namespace stepaside::eval {

struct LioEvalOptions {
  lio::LioConfig config;            ///< `odometry` picks the filter
  /// Seeds the odometry's map before the first frame (lio::Odometry::seed_map): empty for none,
  /// "known" for the scenario's own world (known_map_points), or a PCD file in the map frame.
  std::string prior_map;
  std::filesystem::path out_dir;    ///< lio.json and report.html go here
  bool progress = true;             ///< progress bar on stderr
};

/// One frame's numbers, for the report's plot.
struct LioFrameError {
  double t = 0.0;
  double position_error_m = 0.0;
  double yaw_error_deg = 0.0;
  double deskew_error_m = 0.0;  ///< mean over the frame's points
};

struct LioEvalResult {
  nlohmann::json summary;  ///< what lio.json holds
  std::vector<LioFrameError> frames;
  std::filesystem::path summary_path, report_path;
};

/// The config an odometry on this simulated robot would be given: `base` with the scenario's
/// extrinsics, accelerometer unit and IMU ranges.
lio::LioConfig config_for_scenario(const sim::Scenario& scenario, lio::LioConfig base);

/// The scenario's static world as surface points (world = map frame) every `spacing` m: the
/// floor over the map's extent, the exposed faces of occupied map cells up to the wall height,
/// the boxes' sides and tops, the cylinders' mantles and tops, and the ceiling if there is one.
/// What a robot working in a known map would have as its prior map. Throws
/// std::invalid_argument for spacing <= 0.
std::vector<Eigen::Vector3d> known_map_points(const sim::Scenario& scenario, double spacing = 0.1);

LioEvalResult run_lio_eval(const sim::Scenario& scenario, const LioEvalOptions& options);

}  // namespace stepaside::eval
