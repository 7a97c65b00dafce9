#pragma once
// `stepaside eval perception`: the perception step (free-space detection, clustering, tracking)
// scored against ground truth on a simulated scenario, or run over a real scan sequence with
// poses (KITTI velodyne .bin files), writing perception.json and, for scenarios, report.html.
//
// Scenario scoring (issue 4): the figures and their rules are in perception_scorer.hpp. The
// timing is the CPU time of the perception step per frame (thread CPU clock: the figure does
// not depend on what else the machine runs).

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

#include "perception/kitti_sequence.hpp"
#include "perception/perception_step.hpp"
#include "sim/scenario.hpp"

namespace stepaside::eval {

struct PerceptionEvalConfig {
  double score_from = 0.5;       ///< s
  double moving_speed = 0.2;     ///< m/s
  int min_points_in_view = 25;   ///< points
  double match_distance = 0.75;  ///< m
  double walking_speed_min = 1.0;       ///< m/s
  double walking_speed_max = 1.5;       ///< m/s
  double steady_window = 0.5;           ///< s
  double steady_velocity_change = 0.5;  ///< m/s
  double min_range = 0.5;        ///< m
  double max_range = 20.0;       ///< m
  int snapshots = 8;             ///< in the report

  template <class V>
  void visit(V& v) {
    v("score_from", score_from, "frames before this time are run but not scored, s");
    v("moving_speed", moving_speed, "a person faster than this is moving (their points are dynamic), m/s");
    v("min_points_in_view", min_points_in_view, "points in range for a person to count as in view");
    v("match_distance", match_distance, "largest track-person distance on the ground that pairs them, m");
    v("walking_speed_min", walking_speed_min, "velocity_rmse_mps scores people at least this fast, m/s");
    v("walking_speed_max", walking_speed_max, "and at most this fast, m/s");
    v("steady_window", steady_window,
      "and whose velocity changed by at most steady_velocity_change over this long before the frame, s");
    v("steady_velocity_change", steady_velocity_change,
      "largest change of a walking person's true velocity (vector) over steady_window, m/s");
    v("min_range", min_range, "scored points are at least this far from the sensor, m");
    v("max_range", max_range, "and at most this far, m");
    v("snapshots", snapshots, "frames drawn in report.html");
  }
};

/// Where the scenario run takes its LiDAR poses from.
std::vector<std::string> pose_source_names();  // truth, pointwise, frame

struct PerceptionEvalResult {
  nlohmann::json summary;  ///< what perception.json holds
  nlohmann::json details;  ///< per person and counts, for the console and the report
  std::filesystem::path summary_path, report_path;
};

/// Runs `scenario` in closed loop with its own controller, perceiving with `pose_source`
/// ("truth": each point with the true pose at its time; "pointwise"/"frame": the odometry's
/// deskewed points, started at the true initial pose). Writes out_dir/perception.json and
/// out_dir/report.html. Throws std::invalid_argument for an unknown pose source.
PerceptionEvalResult run_perception_eval(const sim::Scenario& scenario, const std::string& pose_source,
                                         const std::filesystem::path& out_dir,
                                         const perception::PerceptionConfig& perception = {},
                                         const PerceptionEvalConfig& config = {});

/// Runs the perception step over the scans (10 Hz, each scan placed with its one pose: KITTI
/// scans are not deskewed) and writes out_dir/perception.json with the figures that apply to a
/// static scene without labels: false_tracks_per_min (every confirmed track is false),
/// dynamic_points_per_scan, ms_per_frame_median, ms_per_frame_p99.
PerceptionEvalResult run_kitti_perception_eval(const std::vector<perception::PosedScan>& scans,
                                               const std::filesystem::path& out_dir,
                                               const perception::PerceptionConfig& perception = {});

}  // namespace stepaside::eval
