#pragma once
// The Pipeline live on ROS 2 topics (`stepaside node`). Each spin_once() takes every message
// that arrived, converts it and pushes it into the Pipeline, and when a control period is due
// steps the Pipeline and publishes its outputs:
//
//   in   lidar_topic (PointCloud2 with per-point time, or Livox CustomMsg), imu_topic (Imu),
//        odometry_topic (Odometry, optional), goal_topic (PoseStamped)
//   out  cmd_vel_topic (Twist; zero and a logged reason when a needed sensor is stale),
//        odometry_out_topic (Odometry), markers_topic (MarkerArray), avoidance_point_topic
//        (PoseStamped, while avoiding), state_topic (String)
//
// Time: the first stamp received fixes the epoch (whole seconds), and the Pipeline runs in
// seconds since it (core/time.hpp); outgoing stamps are absolute again. With `clock: sensor`
// the Pipeline's time is the newest stamp and a cycle runs when it has advanced by a control
// period, so its watchdog judges each stream's stamps against the newest data of the others;
// a wall-clock watchdog (sensor_silence_timeout) stops the robot when nothing arrives at all.
//
//   Ros2Node node(config, map.get());
//   while (!stop) node.spin_once();

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/occupancy_grid.hpp"
#include "pipeline/pipeline.hpp"
#include "ros2/node_config.hpp"
#include "ros2/node_stats.hpp"

namespace stepaside::ros2 {

class Ros2Node {
 public:
  /// Creates the participant, readers and writers. Throws std::invalid_argument for a bad
  /// config, DdsError when DDS refuses.
  Ros2Node(const Ros2NodeConfig& config, const OccupancyGrid* known_map);
  ~Ros2Node();

  /// Waits for data up to the next control period (at most `max_wait`), handles it, and runs
  /// a cycle when one is due.
  void spin_once(std::chrono::milliseconds max_wait = std::chrono::milliseconds(100));

  const NodeStats& stats() const { return stats_; }
  const pipeline::Pipeline& pipeline() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  NodeStats stats_;
};

}  // namespace stepaside::ros2
