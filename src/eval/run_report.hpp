#pragma once
// The run report: one self-contained HTML file (no network) with an animated top-down replay
// (map, robot footprint, people, the latest LiDAR frame colored by label) and a timeline. The
// page is src/eval/run_report.html; the run's data is embedded in it as JSON.

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

#include "sim/controller.hpp"
#include "sim/scenario.hpp"
#include "sim/world.hpp"

namespace stepaside::eval {

struct RunReportConfig {
  int max_points_per_frame = 1500;  ///< LiDAR points kept per frame for display
  double floor_height = 0.1;        ///< m; returns below are floor and are not drawn
  double top_height = 2.0;          ///< m; returns above (ceilings) are not drawn either

  template <class V>
  void visit(V& v) {
    v("max_points_per_frame", max_points_per_frame, "LiDAR points kept per frame in the report");
    v("floor_height", floor_height, "returns below this height are floor and not drawn, m");
    v("top_height", top_height, "returns above this height (ceilings) are not drawn, m");
  }
};

class RunReportBuilder {
 public:
  RunReportBuilder(const sim::Scenario& scenario, const sim::StaticWorld& world, std::string controller,
                   const Pose3& T_base_lidar, const RunReportConfig& config = {});
  /// One control period: the truth, the new LiDAR frames, each person's clearance to the robot.
  void add(const sim::SensorData& data, const std::vector<double>& clearances);
  /// Writes report.html with `summary` shown beside the replay.
  void write(const std::filesystem::path& path, const nlohmann::json& summary) const;

 private:
  RunReportConfig config_;
  Pose3 T_base_lidar_;
  nlohmann::json data_;
  std::vector<StampedPose> recent_poses_;  ///< to place each LiDAR point with its own pose
};

}  // namespace stepaside::eval
