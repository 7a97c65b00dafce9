#pragma once
// `stepaside replay BAG.mcap --out DIR`: the Pipeline offline on a ROS 2 bag stored as MCAP
// (livox_ros_driver2/CustomMsg or sensor_msgs/PointCloud2 with per-point time, sensor_msgs/Imu,
// optionally nav_msgs/Odometry as external odometry). Topics come from the config or are
// detected by schema name. Messages are fed in log-time order with their header stamps, and the
// Pipeline steps every control period of that clock, exactly as `stepaside node` would live:
// the first stamp fixes the epoch (its whole second), cycles fall on multiples of the period
// since it, and the cycle at t runs once a message stamped after t arrives (or the bag ends), so
// everything stamped up to t (within kCycleStampTolerance) is in it. That is how the simulator's closed
// loop feeds the Pipeline too (a period's data, then the step at its end), so a bag of a
// simulated run replays to the same perception as the run itself (tests/node/check_bag_replay.sh).
//
// Writes DIR/summary.json (topics, per-stream message counts with how many were dropped and
// why, cycles, safety stops, behaviour transitions), DIR/diagnostics.jsonl (one line per
// cycle) and DIR/run.mcap (the inputs as they were, plus /cmd_vel as geometry_msgs/Twist and
// the Pipeline's topics of pipeline/mcap_topics.hpp, which replace the bag's own on those
// topics: summary.json counts them, `replaced_messages`). A message that does not decode is
// dropped and counted; a bag that is not MCAP, or is truncated, gives a clear error (a
// truncated one after replaying what it held).

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pipeline/pipeline.hpp"
#include "pipeline/pipeline_config.hpp"

namespace stepaside::ros2 {

struct ReplayConfig {
  std::string lidar_topic;     ///< empty: the CustomMsg or PointCloud2 channel
  std::string imu_topic;       ///< empty: the Imu channel
  std::string odometry_topic;  ///< empty: the Odometry channel if there is exactly one; "none": no odometry
  bool imu_accel_in_g = true;  ///< the Livox driver's unit
  double control_period = 0.1; ///< s
  std::vector<double> goal;    ///< [x, y, yaw] to go to; empty: stay
  std::vector<double> initial_pose;  ///< [x, y, z, yaw] of the base at the first LiDAR frame; empty: the odometry's own start
  std::string map_frame = "odom";  ///< frame of the odometry's poses (and of the Pipeline topics written out)
  pipeline::PipelineConfig pipeline;

  template <class V>
  void visit(V& v) {
    v("lidar_topic", lidar_topic, "LiDAR topic; empty: detected by schema (CustomMsg, else PointCloud2)");
    v("imu_topic", imu_topic, "IMU topic; empty: detected by schema");
    v("odometry_topic", odometry_topic, "external odometry topic; empty: detected; none: not used");
    v("imu_accel_in_g", imu_accel_in_g, "linear_acceleration is in g (Livox driver) and is scaled by 9.80665");
    v("control_period", control_period, "Pipeline cycle period on the bag's clock, s");
    v("goal", goal, "[x, y, yaw] in the odometry frame to go to; empty: hold the start pose");
    v("initial_pose", initial_pose,
      "[x, y, z, yaw] of the base in the map frame at the first LiDAR frame (full perception's odometry starts there); "
      "empty: the odometry initialises itself from a static period");
    v("map_frame", map_frame, "frame of the odometry's poses and of the Pipeline's topics in run.mcap (pipeline/mcap_topics.hpp)");
    v("pipeline", pipeline, "the Pipeline");
  }
};

/// A cycle due at t takes the messages stamped up to t + this: stamps are quantised to ns and
/// absolute seconds in a double carry about 0.2 us, so a message meant for t may read a hair late.
inline constexpr double kCycleStampTolerance = 1e-4;  // s

/// Replays `bag` into `out_dir`; returns the summary. Throws formats::FormatError for a file
/// that cannot be read at all, std::invalid_argument for topics that cannot be resolved.
/// `on_cycle`, when given, is called after every Pipeline cycle (e.g. to build a report).
nlohmann::json replay_bag(const std::filesystem::path& bag, const ReplayConfig& config,
                          const std::filesystem::path& out_dir,
                          const std::function<void(const pipeline::Pipeline&)>& on_cycle = {});

}  // namespace stepaside::ros2
