#pragma once
// The run report: one self-contained HTML file (no network) with an animated top-down replay
// (map, robot footprint, people, the latest LiDAR frame colored dynamic/static) and a timeline.
// The page is src/eval/run_report.html; the run's data is embedded in it as JSON.
//
// When the controller is a Pipeline (proactive, conventional, ...) every period also carries
// that cycle's layers (docs/report.md says how to read them):
//   - the tracks, each with its predicted path and 95 % uncertainty ellipses (the EKF horizon's
//     covariances) and the conflict-risk flag with the time to the closest approach;
//   - the potential field U of equations 5-7 as a heat map, downsampled to `field_cell` and
//     kept at most every `field_period` while the avoidance stage runs;
//   - the avoidance candidates with their Q(x) of equation 8, the chosen point x* and x_g;
//   - the TEB band, the global path (stored once per distinct path), the behaviour state and
//     the per-stage timings.
// Numbers are rounded (centimetres, milliseconds to 0.01) and binary layers are base64, so a
// 30 s run stays a few megabytes.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "pipeline/diagnostics.hpp"
#include "pipeline/pipeline.hpp"
#include "sim/controller.hpp"
#include "sim/scenario.hpp"
#include "sim/world.hpp"

namespace stepaside::eval {

struct RunReportConfig {
  int max_points_per_frame = 1500;  ///< LiDAR points kept per frame for display
  double floor_height = 0.1;        ///< m; returns below are floor and are not drawn
  double top_height = 2.0;          ///< m; returns above (ceilings) are not drawn either
  double field_cell = 0.2;          ///< m, cell of the downsampled potential field
  double field_period = 0.3;        ///< s, shortest time between two field snapshots
  int horizon_stride = 3;           ///< every n-th predicted step gets a drawn ellipse
  int max_candidates = 300;         ///< best-scored avoidance candidates kept per cycle

  template <class V>
  void visit(V& v) {
    v("max_points_per_frame", max_points_per_frame, "LiDAR points kept per frame in the report");
    v("floor_height", floor_height, "returns below this height are floor and not drawn, m");
    v("top_height", top_height, "returns above this height (ceilings) are not drawn, m");
    v("field_cell", field_cell, "cell of the potential-field heat map (the field is averaged onto it), m");
    v("field_period", field_period, "shortest time between two potential-field snapshots, s");
    v("horizon_stride", horizon_stride, "every n-th step of a predicted path is drawn with its 95 % ellipse");
    v("max_candidates", max_candidates, "avoidance candidates kept per cycle (the best Q first; x* always)");
  }
};

class RunReportBuilder {
 public:
  /// Throws std::invalid_argument for a config that cannot work (field_cell or field_period not
  /// positive and finite, horizon_stride < 1, max_candidates < 1, max_points_per_frame < 1).
  RunReportBuilder(const sim::Scenario& scenario, const sim::StaticWorld& world, std::string controller,
                   const Pose3& T_base_lidar, const RunReportConfig& config = {});
  /// One control period: the truth, the new LiDAR frames, each person's clearance to the robot
  /// and, when the controller is a Pipeline that has stepped on this data, the Pipeline (its
  /// cycle's diagnostics and potential field are recorded; null for other controllers).
  void add(const sim::SensorData& data, const std::vector<double>& clearances,
           const pipeline::Pipeline* pipeline = nullptr);
  /// One cycle of a Pipeline run without ground truth (a replayed bag): the robot where the
  /// Pipeline puts it, the LiDAR points as it placed and labelled them, its tracks, no people.
  void add_cycle(const pipeline::Pipeline& pipeline);
  /// The length of the timeline, s (the scenario's duration unless set).
  void set_duration(double seconds);
  /// Writes report.html with `summary` shown beside the replay.
  void write(const std::filesystem::path& path, const nlohmann::json& summary) const;

 private:
  nlohmann::json cycle_json(const pipeline::Pipeline& pipeline);
  /// frame["lidar"] from the points to draw (label 0 static, > 0 dynamic), within the budget.
  void add_lidar(nlohmann::json& frame, std::vector<std::pair<Eigen::Vector3d, std::int32_t>> kept) const;
  /// The Pipeline's own points (map frame, its free-space test's labels) between floor and top.
  std::vector<std::pair<Eigen::Vector3d, std::int32_t>> pipeline_points(const pipeline::Pipeline& pipeline) const;
  bool in_band(const Eigen::Vector3d& w) const;  ///< between floor_height and top_height
  nlohmann::json track_json(const pipeline::TrackDiagnostics& track, Time now);
  nlohmann::json avoidance_json(const planning::AvoidanceChoice& choice, const planning::AvoidanceGoal& field_goal);
  /// Index into data_["fields"] of a snapshot of the field for this cycle (a new one at most
  /// every field_period), or -1 when there is no usable field.
  int field_snapshot(Time t, const planning::LocalCostmap& costmap, const planning::PotentialField& field);
  /// Index into data_["paths"] (a path equal to the previous one is not stored again).
  int path_index(const std::vector<Eigen::Vector2d>& path);

  RunReportConfig config_;
  Pose3 T_base_lidar_;
  nlohmann::json data_;
  std::vector<StampedPose> recent_poses_;  ///< to place each LiDAR point with its own pose
  int dropped_non_finite_ = 0;  ///< values left out (a track, a pose, a candidate): the page shows the count
  std::optional<Time> last_field_time_;
  int last_field_ = -1;
  std::vector<Eigen::Vector2d> last_path_;
  int last_path_index_ = -1;
};

}  // namespace stepaside::eval
